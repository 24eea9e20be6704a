"""A lean loop over Lark's LALR table, for text that reads without a syntax error.

Lark's parser loop (`ParserState.feed_token`) is a method call per token that looks
up the action, asserts it is not the end state (a comparison that runs Python code
when the action is a rule) and hashes the rule to find its callback: on Scheme
source, where tokens are a few characters long, that was over half of the reading
time. `LalrLoop` runs the same table with the same callbacks, in the same order, with
each state's actions prepared once: what the builder is given, and so what is read,
is the same. Anything unusual (a syntax error, an error raised by a callback, or a
Lark whose objects are laid out otherwise) is left to Lark itself: the caller parses
the text again with Lark, which gives exactly the error it always gave.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from typing import Any

from lark import Lark
from lark.parsers.lalr_analysis import Shift


class LalrLoop:
    """Lark's LALR table of one parser, each action prepared as a tuple."""

    def __init__(self, lark: Lark, lex: Callable[[str], Any]) -> None:
        inner = lark.parser.parser.parser
        table = inner.parse_table
        callbacks = inner.callbacks
        start = lark.options.start[0]
        self.lex = lex
        self.start = table.start_states[start]
        self.end = table.end_states[start]
        # a shift: (next state, None, 0, None); a reduction: (None, the rule's
        # callback, how many values it takes, the name of the rule's nonterminal)
        self.states: dict[Any, dict[str, tuple[Any, Any, int, Any]]] = {
            state: {
                key: (arg, None, 0, None)
                if action is Shift
                else (None, callbacks[arg], len(arg.expansion), arg.origin.name)
                for key, (action, arg) in actions.items()
            }
            for state, actions in table.states.items()
        }
        self.terminal_callbacks = {k: v for k, v in callbacks.items() if isinstance(k, str)}

    def parse(self, text: str) -> Any:
        """What Lark's parse of `text` returns; raises (anything) where it would not
        simply succeed, and the caller then asks Lark."""
        states, on_terminal = self.states, self.terminal_callbacks
        state_stack = [self.start]
        value_stack: list[Any] = []
        push_state, push_value = state_stack.append, value_stack.append
        end = self.end
        for token in itertools.chain(self.lex(text), (None,)):  # None: the end of the text
            kind = "$END" if token is None else token.type
            while True:
                new, reduce, size, origin = states[state_stack[-1]][kind]
                if new is not None:
                    if token is None:
                        raise ValueError("a shift at the end of the text")  # Lark: an assertion
                    push_state(new)
                    callback = on_terminal.get(kind)
                    push_value(token if callback is None else callback(token))
                    break
                if size:
                    args = value_stack[-size:]
                    del state_stack[-size:]
                    del value_stack[-size:]
                else:
                    args = []
                push_value(reduce(args))
                push_state(states[state_stack[-1]][origin][0])
                if token is None and state_stack[-1] == end:  # the start rule is complete
                    return value_stack[-1]
