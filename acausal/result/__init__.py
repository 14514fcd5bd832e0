from .mat4 import Mat4Error, read_mat4, write_mat4
from .result import Result, ResultFileError, UnknownVariableError
