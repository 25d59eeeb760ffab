"""Exceptions of the workbench.

Every error that bad input can cause is a :class:`CagdError`, which is a ``ValueError``, and its
message names the problem and where it is (``knot vector decreases at index 7``).
"""


class CagdError(ValueError):
    """Base class of all errors about bad input or failed geometry."""


class GeometryError(CagdError):
    """Control points, weights or other geometric data are invalid (NaN, wrong shape, weight <= 0)."""


class DegreeError(CagdError):
    """A degree is out of range (for example degree < 1)."""


class KnotVectorError(CagdError):
    """A knot vector decreases, has the wrong length, or a multiplicity is too high."""


class DomainError(CagdError):
    """A parameter lies outside the domain of a curve or surface."""


class ToleranceError(CagdError):
    """A tolerance is not a finite positive number."""


class ConvergenceError(CagdError):
    """An iterative algorithm exceeded its work bound; the message says which bound."""


class CertificationError(CagdError):
    """A bound could not be certified (for example a derivative bound at a cusp)."""


class TopologyError(CagdError):
    """A mesh (T-mesh, quad mesh) violates a topological rule; the message names the face or vertex."""


class SelectionError(CagdError):
    """A GUI command was run without the selection it needs; the message says what to select."""


class ResourceError(CagdError):
    """A request would need more memory or work than the documented limit; the message says how much."""


class FormatError(CagdError):
    """A file does not follow its format; the message names the file, the line and the record."""


class CancelledError(CagdError):
    """The user cancelled a long computation; the last good result stays."""
