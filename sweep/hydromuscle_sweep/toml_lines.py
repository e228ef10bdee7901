"""Where a key sits in a TOML file, for error messages (Python's ``tomllib`` reports
syntax errors with their line but keeps no positions for valid documents).

The scan follows table headers (``[a.b]``, ``[[group]]`` counted per array) and
``key = value`` lines, bare or quoted keys; a key inside an inline table is reported at
its parent key's line.
"""

import re

_HEADER = re.compile(r"^\s*(\[\[?)\s*([^\]]+?)\s*\]\]?\s*(#.*)?$")
_KEY = re.compile(r'^\s*("(?:[^"\\]|\\.)*"|\'[^\']*\'|[A-Za-z0-9_.-]+)\s*=')


def _split_dotted(s):
    parts, cur, quote = [], "", None
    for ch in s:
        if quote:
            if ch == quote:
                quote = None
            else:
                cur += ch
        elif ch in "\"'":
            quote = ch
        elif ch == ".":
            parts.append(cur.strip())
            cur = ""
        else:
            cur += ch
    parts.append(cur.strip())
    return parts


def _unquote(k):
    if len(k) >= 2 and k[0] == k[-1] and k[0] in "\"'":
        return k[1:-1]
    return k


class KeyLines:
    """Line numbers (1-based) of the tables and keys of one TOML text."""

    def __init__(self, text):
        self.tables = {}
        self.keys = {}
        counts = {}
        table = ()
        for n, line in enumerate(text.splitlines(), start=1):
            m = _HEADER.match(line)
            if m and not _KEY.match(line):
                names = tuple(_split_dotted(m.group(2)))
                if m.group(1) == "[[":
                    i = counts.get(names, 0)
                    counts[names] = i + 1
                    table = names[:-1] + ((names[-1], i),)
                else:
                    table = self._resolve(names, counts)
                self.tables.setdefault(table, n)
                continue
            k = _KEY.match(line)
            if k:
                key = _unquote(k.group(1))
                self.keys.setdefault(table + (key,), n)

    @staticmethod
    def _resolve(names, counts):
        # `[group.parameters]` after the i-th `[[group]]` belongs to that element
        out = []
        for j, name in enumerate(names):
            prefix = tuple(names[: j + 1])
            if prefix in counts:
                out.append((name, counts[prefix] - 1))
            else:
                out.append(name)
        return tuple(out)

    def line(self, *path):
        """Line of `path` (table names, ``(array, index)`` pairs, then the key); the
        nearest enclosing table's header line when the key itself is not found; 0 when
        nothing matches."""
        path = tuple(path)
        while path:
            if path in self.keys:
                return self.keys[path]
            if path in self.tables:
                return self.tables[path]
            path = path[:-1]
        return 0
