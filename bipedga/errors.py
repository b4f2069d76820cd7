"""The one exception type bipedga raises for problems a user can fix; the CLI prints it as one line."""


class BipedgaError(Exception):
    """A problem with the user's input or environment, described in one line that names it."""
