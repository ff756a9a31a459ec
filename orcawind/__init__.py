"""orcawind: floating offshore wind turbines, simulated platform-first."""

__version__ = "0.1.0"
