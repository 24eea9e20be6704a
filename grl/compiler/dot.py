"""A linked network as Graphviz DOT (`grl show --dot`, the notebook's `,show --dot`)."""

from __future__ import annotations


def network_dot(net, name: str | None = None) -> str:
    """The network as Graphviz DOT: one node per signal, an edge per input read."""

    def quoted(text: str) -> str:
        return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'

    nodes = [n for n in net.nodes if n.kind != "const"]
    if name:  # only what the named signal depends on
        wanted, stack = set(), [n for n in nodes if n.label == name]
        while stack:
            n = stack.pop()
            if id(n) not in wanted:
                wanted.add(id(n))
                stack.extend(a for a in n.args if a.kind != "const")
        nodes = [n for n in nodes if id(n) in wanted]
    lines = ["digraph grl {", "  rankdir=LR;", "  node [shape=box, fontname=Helvetica];"]
    for n in nodes:
        shape = {"input": "ellipse", "state": "box3d", "clock": "ellipse"}.get(n.kind, "box")
        what = n.op if n.kind in ("op", "state") else n.kind
        label = quoted(n.label)[:-1] + r"\n" + what + '"'  # DOT's line break
        lines.append(f"  n{n.order} [label={label}, shape={shape}];")
    shown = {id(n) for n in nodes}
    for n in nodes:
        for a in n.args:
            if id(a) in shown:
                lines.append(f"  n{a.order} -> n{n.order};")
    lines.append("}")
    return "\n".join(lines)
