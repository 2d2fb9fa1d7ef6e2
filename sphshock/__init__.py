"""sphshock: SPH for shock loading of layered materials (Zisis & van der Linden 2013)."""

__version__ = "0.2.0"
