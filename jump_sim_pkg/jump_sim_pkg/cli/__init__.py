"""jumpctl, the designer's command line, and its daemon."""
