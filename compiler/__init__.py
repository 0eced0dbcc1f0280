"""tgc, the Taskography compiler: planning domains in YAML and PDDL, compiled through one IR."""

__version__ = "0.1.0"
