# The same checks as .ci/run, with the tools of the project's environment
# (pip install -e ".[dev]"; pre-commit install).
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: ruff check --force-exclude
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format
        entry: ruff format --force-exclude --check
        language: system
        types: [python]
      - id: mypy
        name: mypy (runtime, blocks)
        # over the installed package: the source folders become cpgflow.* only when installed
        entry: sh -c 'cd /tmp && mypy --config-file "$OLDPWD/pyproject.toml" -p cpgflow.runtime -p cpgflow.blocks'
        language: system
        pass_filenames: false
        types: [python]
