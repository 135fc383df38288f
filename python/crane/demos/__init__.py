"""The main job (`python -m crane.demos.demo`) and its parts: results,
plots and a summary under out/ (see crane's docstring)."""
