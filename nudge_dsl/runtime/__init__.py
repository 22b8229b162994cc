"""The runtime: a compiled rule program as the meta policy over neural options."""
