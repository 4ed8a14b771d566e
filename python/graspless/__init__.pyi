from ._errors import (
    ControlError as ControlError,
    Error as Error,
    FenceError as FenceError,
    FileError as FileError,
    GeometryError as GeometryError,
    InputError as InputError,
    InternalError as InternalError,
    OutOfRangeError as OutOfRangeError,
    PlanningError as PlanningError,
    PushError as PushError,
    SlidingError as SlidingError,
    StablePushError as StablePushError,
    TooMuchWorkError as TooMuchWorkError,
    TransferError as TransferError,
)
from ._graspless import *
from ._graspless import __version__ as __version__
