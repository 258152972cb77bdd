if __name__ != "subdivstudio.resources":  # one copy of every module: this folder is subdivstudio.resources
    raise ImportError(
        "resources/ is the package subdivstudio.resources; import it by that name "
        f"(after pip install -e .), not as {__name__!r}"
    )
