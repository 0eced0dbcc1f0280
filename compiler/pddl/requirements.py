"""The requirements of PDDL that tgc does not plan with, and what each one is; both readers
refuse them by name."""

UNSUPPORTED_REQUIREMENTS = {
    ":numeric-fluents": "numeric fluents",
    ":fluents": "numeric fluents",
    ":object-fluents": "object fluents",
    ":durative-actions": "durative actions",
    ":duration-inequalities": "durative actions",
    ":continuous-effects": "continuous effects",
    ":timed-initial-literals": "timed initial literals",
    ":time": "continuous time",
    ":preferences": "preferences",
    ":constraints": "state-trajectory constraints",
}
