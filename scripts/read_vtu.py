"""Minimal reader of the VTU files alesph writes (deal.II's zlib-compressed
base64 binary or ASCII DataArrays): read_vtu(file) -> {name: numpy array}
with 'Points' and every point-data field. For the benchmark scripts, which
must not need ParaView's Python."""
import re, base64, zlib, struct, sys, numpy as np
def read_vtu(fn):
    txt = open(fn).read()
    out = {}
    for m in re.finditer(r'<DataArray([^>]*)>\s*([^<]*)</DataArray>', txt):
        attrs, body = m.group(1), m.group(2).strip()
        name = re.search(r'Name="([^"]*)"', attrs)
        name = name.group(1) if name else 'Points'
        fmt = re.search(r'format="([^"]*)"', attrs).group(1)
        typ = re.search(r'type="([^"]*)"', attrs).group(1)
        nc = re.search(r'NumberOfComponents="(\d+)"', attrs); nc = int(nc.group(1)) if nc else 1
        dt = {'Float32': '<f4', 'Float64': '<f8', 'Int32': '<i4', 'UInt8': 'u1', 'Int64': '<i8', 'UInt32': '<u4'}[typ]
        if fmt == 'ascii':
            a = np.array(body.split(), dtype=float)
        else:
            # header: 3 + nblocks uint32, base64 on its own
            hdr0 = base64.b64decode(body[:8]);
            nb = struct.unpack('<I', hdr0[:4])[0]
            hlen = 4 * (3 + nb); hb64 = 4 * ((hlen + 2) // 3)
            hdr = struct.unpack('<%dI' % (3 + nb), base64.b64decode(body[:hb64])[:hlen])
            data = base64.b64decode(body[hb64:])
            raw = b''; pos = 0
            for k in range(nb):
                raw += zlib.decompress(data[pos:pos + hdr[3 + k]]); pos += hdr[3 + k]
            a = np.frombuffer(raw, dtype=dt).astype(float)
        if nc > 1: a = a.reshape(-1, nc)
        if name in out and name == 'Points': continue
        out[name] = a
    return out
if __name__ == '__main__':
    d = read_vtu(sys.argv[1])
    for k, v in d.items(): print(k, v.shape)
