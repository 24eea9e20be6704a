"""plans: actions and plans (SPEC §8.2-§8.3): `define-action` and `define-plan`
(forms.py, writing their code with syntax.py), what they build (model.py), the plan →
FSM compiler (fsm.py), the code they emit (emit.py), and the plan forms, one entry
each (vocabulary.py). Actions and plans reach the compiler and the runtime only as
state-machine elements (grl/signals/machine.py), linked as one family (linking.py).

Importing the package registers its forms as a library of the Runtime; the behavior
library is imported first, so it installs first whatever a program imported first.
"""

import grl.behaviors  # noqa: F401  (registers the behavior library before this one)
from grl.signals.library import add_library

from .forms import install

add_library("plans", install)
