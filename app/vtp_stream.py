"""A curve as VTK XML PolyData (.vtp) written as a stream of chunks, for curves too big to be encoded in
memory: VTK's writer builds the whole base64 text (4/3 of the data), and its copies for the read-back
check took 4.7 GB for 16.7 million points, over the 2 GiB budget.

The file is the format VTK's own readers take (``vtkXMLPolyDataReader``, ``pyvista.read``): one polyline
cell through every point (closed: back to the first), the point arrays in float64, all in one
``AppendedData`` section of raw little-endian bytes, each block preceded by its byte count as a UInt64
(``header_type="UInt64"``).  Pure numpy: at most one chunk of points is copied at a time."""

from __future__ import annotations

import numpy as np

CHUNK = 2**18  # points a chunk


def _blocks(Q, closed: bool, scalars: dict):
    """(xml tag attributes, byte count, chunk generator) of each appended array, in file order."""
    n = len(Q)
    m = n + (1 if closed else 0)

    def points():
        for i in range(0, n, CHUNK):
            part = np.asarray(Q[i : i + CHUNK], dtype="<f8")
            if part.shape[1] == 2:
                part = np.c_[part, np.zeros(len(part))]
            yield np.ascontiguousarray(part, dtype="<f8").tobytes()

    def values(v):
        def gen():
            for i in range(0, n, CHUNK):
                yield np.ascontiguousarray(v[i : i + CHUNK], dtype="<f8").tobytes()

        return gen

    def connectivity():
        for i in range(0, m, CHUNK):
            yield (np.arange(i, min(i + CHUNK, m), dtype="<i8") % n).tobytes()

    out = [
        (f'type="Float64" Name="{name}" format="appended"', n * 8, values(np.asarray(v))) for name, v in scalars.items()
    ]
    out.append(('type="Float64" Name="Points" NumberOfComponents="3" format="appended"', n * 24, points))
    out.append(('type="Int64" Name="connectivity" format="appended"', m * 8, connectivity))
    out.append(('type="Int64" Name="offsets" format="appended"', 8, lambda: iter([np.array([m], "<i8").tobytes()])))
    return out


def vtp_chunks(Q, closed: bool, scalars: dict | None = None):
    """The bytes of the .vtp file of the polyline through ``Q`` ((n, 2) or (n, 3); z = 0 for 2-D) with
    the point arrays ``scalars`` (name -> n values), as an iterator of chunks."""
    scalars = dict(scalars or {})
    n = len(Q)
    blocks = _blocks(Q, closed, scalars)
    offset, tags = 0, []
    for attrs, size, _ in blocks:
        tags.append(f'<DataArray {attrs} offset="{offset}"/>')
        offset += 8 + size
    k = len(scalars)
    point_data = (
        f'      <PointData Scalars="{next(iter(scalars))}">\n'
        + "".join(f"        {t}\n" for t in tags[:k])
        + "      </PointData>\n"
        if k
        else ""
    )
    head = (
        '<?xml version="1.0"?>\n'
        '<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">\n'
        "  <PolyData>\n"
        f'    <Piece NumberOfPoints="{n}" NumberOfVerts="0" NumberOfLines="1" NumberOfStrips="0" '
        'NumberOfPolys="0">\n'
        f"{point_data}"
        f"      <Points>\n        {tags[k]}\n      </Points>\n"
        f"      <Lines>\n        {tags[k + 1]}\n        {tags[k + 2]}\n      </Lines>\n"
        "    </Piece>\n  </PolyData>\n"
        '  <AppendedData encoding="raw">\n   _'
    )
    yield head.encode("ascii")
    for _, size, gen in blocks:
        yield np.array([size], "<u8").tobytes()
        yield from gen()
    yield b"\n  </AppendedData>\n</VTKFile>\n"
