"""The `nudge` command line: a thin typer layer over the library (installed as `nudge_dsl.cli`)."""
