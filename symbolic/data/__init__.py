"""The built-in cases and building of the command line, as TOML."""
