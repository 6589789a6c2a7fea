"""The exceptions of the jumpopt package.

Bad input (a robot or task file, a task changed in Python, an argument that stands for a
command-line flag) raises :class:`InputError`, a :class:`ValueError` that names the file and the
field. Misuse of the API (an array of the wrong size) raises a plain :class:`ValueError` or
:class:`TypeError`. A solve that fails is not an exception: it is a :class:`jumpopt.Result`
whose ``status`` says why.
"""


class InputError(ValueError):
    """Bad input, located: ``file`` is where it came from (the robot or task file, or the
    argument or method that passed the value, e.g. ``starts`` or ``Task.set``; '' when the
    field says it all), ``field`` the offending field's path (``joints[1].link.mass``,
    ``knots``, ``until``) and ``message`` what was expected. ``str(error)`` reads
    ``FILE: FIELD: MESSAGE``, as the CLI prints it."""

    def __init__(self, text, file="", field="", message=""):
        super().__init__(text)
        self.file = file
        self.field = field
        self.message = message or text


class GnuplotMissing(RuntimeError):
    """jumpopt.report() found no gnuplot to draw the figures with (Debian's gnuplot-nox, or
    $JUMPOPT_GNUPLOT)."""
