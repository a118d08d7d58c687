"""Direct collocation of periodic optimal-control problems with free period (``periodic``), the
station's power cycle on it (``station_cycle``) and the Floquet stability of a cycle
(``floquet``)."""
