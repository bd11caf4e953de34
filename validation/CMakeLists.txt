# validation: FieldError, the error the libraries' Validate functions throw, naming the field as
# data. Header-only; depends on nothing but the standard library, so that every library from sim/
# and detect/ up may use it.
add_library(subfdc_validation INTERFACE)
target_include_directories(subfdc_validation INTERFACE ${PROJECT_SOURCE_DIR})
