"""Direct collocation of periodic optimal-control problems with free period (``periodic``) and
the Floquet stability of a cycle (``floquet``)."""
