"""What the benchmark scripts' measuring halves share: reading the files a
tool run left behind (a missing or unreadable file is None, not an error:
the tables say which run left nothing), and a weld log's columns."""
import json


def read_text(path):
    try:
        with open(path) as f:
            return f.read().strip()
    except OSError:
        return None


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def log_rows(f, columns):
    """The rows of a weld log (docs/INTERFACES.md: '#' metadata lines, a
    header, comma-separated values) open as f, each as the tuple of the
    named columns' values."""
    index = None
    for line in f:
        if line.startswith("#"):
            continue
        fields = line.rstrip("\n").split(",")
        if index is None:
            index = [fields.index(c) for c in columns]
            continue
        yield tuple(float(fields[i]) for i in index)
