"""Research scripts: each answers one question of the notebook (studies/README.md); run as `python -m studies.NAME`."""
