"""``python -m subdivstudio.schemes.prepare``: compile the kernels into the disk cache and print what is in
use as JSON.  The studio runs it in a child process on a cold cache (the child loads no GUI toolkit, so the
compile cannot meet a render), shows a message while it waits, then loads the result (docs/kernels.md)."""
import json

from .kernels import warm_up

if __name__ == "__main__":
    print(json.dumps(warm_up()))
