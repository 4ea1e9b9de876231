"""Pure drawing helpers: RViz marker geometry and the session timeline picture."""
