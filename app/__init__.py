if __name__ != "subdivstudio.app":  # one copy of every module: this folder is subdivstudio.app
    raise ImportError(
        f"app/ is the package subdivstudio.app; import it by that name (after pip install -e .), not as {__name__!r}"
    )
