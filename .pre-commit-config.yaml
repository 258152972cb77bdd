# Checks for contributors, run on `git commit` once installed: pip install pre-commit && pre-commit install
# (or on demand: pre-commit run --all-files). They run the tools of the development environment
# (`make venv`: ruff, mypy and import-linter from the dev extra), with the configuration in pyproject.toml
# and setup.cfg, as `make lint` does.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: ruff check --force-exclude
        language: system
        types_or: [python, pyi, jupyter]
      - id: ruff-format
        name: ruff format
        entry: ruff format --force-exclude
        language: system
        types_or: [python, pyi, jupyter]
      - id: mypy
        name: mypy (schemes, analysis)
        entry: python -m tests.typecheck
        language: system
        pass_filenames: false
        files: ^(schemes|analysis)/.*\.py$
      - id: import-linter
        name: import-linter (app -> analysis -> schemes)
        entry: python -m tests.lint_imports
        language: system
        pass_filenames: false
        files: \.py$
