"""The confirmatory study of results/confirmatory/PROTOCOL.md: its runner, harvest and report."""
