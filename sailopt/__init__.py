"""sailopt: optimisation-based design of a swaying toroidal-sail wind power station on a six-leg
parallel manipulator (SHOLKOR).  Layers, bottom to top: ``backend`` → ``physics`` → ``problems`` →
``studies`` → ``reports`` → ``cli``; see ARCHITECTURE.md."""

__version__ = "0.1.0"
