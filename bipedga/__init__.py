"""bipedga: evolve neural rhythm generators for the 5-link, 6-DOF biped of Paul's bilateral-decoupling paper."""

__version__ = "0.1.0"
