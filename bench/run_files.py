"""What the benchmark scripts' measuring halves share: reading the files a
tool run left behind (a missing or unreadable file is None, not an error:
the tables say which run left nothing)."""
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
