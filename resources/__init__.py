if __name__ != "subdivstudio.resources":  # one copy of every module: this folder is subdivstudio.resources
    raise ImportError(f"resources/ is the package subdivstudio.resources; import it by that name (after pip install -e .), "
                      f"not as {__name__!r}")
