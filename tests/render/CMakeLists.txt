# Tests of the render library.
