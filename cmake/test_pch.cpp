// The translation unit that builds the tests' precompiled header (cmake/legato_options.cmake,
// legato_test_pch): the header is what it compiles; it defines nothing.
