"""Fuzzing irrt's parsers: the targets (:mod:`fuzz.targets`), their seed corpora
(:mod:`fuzz.seeds`) and the coverage-guided driver (``fuzz/run.py``, atheris).
See fuzz/README.md."""
