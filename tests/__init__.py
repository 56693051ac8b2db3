"""The tests, mirroring the package derivations/ (README, "Tests mirror the package"): a package, so that
test modules are imported as ``tests.<sub>.test_<name>`` and the shared helpers as ``tests.<helper>``."""
