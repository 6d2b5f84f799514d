"""Integration tests (a built workspace, sourced). A package, so that pytest puts test/ on the
path and a test can use a unit test's helpers as ``unit.<package>.test_<module>``."""
