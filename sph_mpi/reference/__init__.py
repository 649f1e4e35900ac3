"""Exact solutions and published experimental data the bundled cases are validated against."""
