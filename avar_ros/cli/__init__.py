"""The avar command-line tool."""
