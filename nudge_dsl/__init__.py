"""nudge-dsl: declarative logic programs as interpretable meta policies over neural options."""

__version__ = "0.1.0"
