"""Where the compiled lexicon lives and how it is made (``python -m semantic.lexicon_cache``).

The file is ``<ANCHOR_VAR_DIR>/cache/lexicon/wordnet-lexicon-<key>.json`` (generated data,
never committed; ``make setup`` builds it). The key is a digest of the lexicon's
``FORMAT`` (bump it when the columns change), the source of the modules that turn synsets
into records (``semantic/wordnet.py``, ``semantic/concepts.py``) and the corpus files'
names, sizes and modification times: a change to any of them makes a new file, so a stale
lexicon is never read. :func:`load_lexicon` reads the file (about 1 s), or compiles it
from NLTK when it is missing or unreadable (30-70 s here, then written for the next start).

    python -m semantic.lexicon_cache            # build unless current (make setup runs it)
    python -m semantic.lexicon_cache --force    # rebuild
"""

from __future__ import annotations

import argparse
import hashlib
import logging
import os
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Final

from semantic.errors import LexiconError, WordNetUnavailableError
from semantic.lexicon import FORMAT, Lexicon, column_sizes, compile_lexicon
from semantic.wordnet import WordNet

log = logging.getLogger(__name__)

# The modules that decide what a record holds; the columns' layout is lexicon.FORMAT.
_SOURCES: Final = ("wordnet.py", "concepts.py")
_KEEP: Final = 3  # lexicon files kept per folder (checkouts sharing var/ need their own)
# One lexicon per file and process (it is immutable; layers and tests share it), kept with
# the file's size and modification time: a rewritten file is read again.
_loaded: dict[Path, tuple[tuple[int, int] | None, Lexicon]] = {}
_lock = threading.Lock()


def default_dir() -> Path:
    from anchoring.store.embedded import var_dir

    return var_dir() / "cache" / "lexicon"


def lexicon_key(wordnet: WordNet) -> str:
    """The digest naming the lexicon of this corpus and this code.

    Raises:
        WordNetUnavailableError: no corpus.
    """
    digest = hashlib.sha1(f"lexicon format {FORMAT}".encode(), usedforsecurity=False)
    here = Path(__file__).resolve().parent
    for name in _SOURCES:
        digest.update((here / name).read_bytes())
    for path in wordnet.corpus_files():
        stat = path.stat()
        digest.update(f"{path.name} {stat.st_size} {stat.st_mtime_ns}".encode())
    return digest.hexdigest()[:20]


def lexicon_path(wordnet: WordNet, directory: Path | None = None) -> Path:
    """Raises: WordNetUnavailableError: no corpus."""
    return (directory or default_dir()) / f"wordnet-lexicon-{lexicon_key(wordnet)}.json"


def build_lexicon(wordnet: WordNet, progress: Callable[[int], None] | None = None) -> Lexicon:
    """Compile the lexicon from NLTK (loads the corpus).

    Raises:
        WordNetUnavailableError: no corpus.
        LexiconError: the compiled lexicon does not rebuild NLTK's records.
    """
    key = lexicon_key(wordnet)
    return compile_lexicon(
        wordnet.all_records(),
        wordnet.sense_index(),
        wordnet.exception_map(),
        key=key,
        progress=progress,
    )


def load_lexicon(
    wordnet: WordNet,
    directory: Path | None = None,
    *,
    build: bool = True,
    progress: Callable[[int], None] | None = None,
) -> Lexicon:
    """The lexicon of ``wordnet``'s corpus: read from its file, else compiled and written;
    once per process (later calls share it).

    A file that cannot be written (read-only folder) is logged; the lexicon is used anyway.

    Raises:
        WordNetUnavailableError: no corpus.
        LexiconError: no current file and ``build`` is false, or compiling failed.
    """
    path = lexicon_path(wordnet, directory)
    with _lock:
        shared = _loaded.get(path)
    if shared is not None and shared[0] == _signature(path):
        return shared[1]
    lexicon = _read_or_build(path, wordnet, build=build, progress=progress)
    with _lock:
        _loaded[path] = (_signature(path), lexicon)
    return lexicon


def _signature(path: Path) -> tuple[int, int] | None:
    try:
        stat = path.stat()
    except OSError:
        return None
    return (stat.st_size, stat.st_mtime_ns)


def _read_or_build(
    path: Path, wordnet: WordNet, *, build: bool, progress: Callable[[int], None] | None
) -> Lexicon:
    """Raises: as :func:`load_lexicon`."""
    if path.exists():
        try:
            lexicon = Lexicon.from_bytes(path.read_bytes())
        except (OSError, LexiconError) as exc:
            log.warning("ignoring the lexicon file %s (%s)", path, exc)
        else:
            if lexicon.key == path.stem.rsplit("-", 1)[-1]:
                return lexicon
            log.warning("ignoring the lexicon file %s (it names another key)", path)
    if not build:
        raise LexiconError(f"no compiled lexicon at {path}: run python -m semantic.lexicon_cache")
    log.info("compiling the WordNet lexicon (once; about 20 s) into %s", path)
    lexicon = build_lexicon(wordnet, progress)
    try:
        _write(path, lexicon.to_bytes())
    except OSError as exc:
        log.warning("could not write the lexicon to %s (%s); it is rebuilt next time", path, exc)
    return lexicon


def _write(path: Path, raw: bytes) -> None:
    """Write atomically (several processes may build at once), then prune old files."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name, suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    others = sorted(
        (p for p in path.parent.glob("wordnet-lexicon-*.json") if p != path),
        key=lambda p: p.stat().st_mtime,
        reverse=True,
    )
    for old in others[_KEEP - 1 :]:
        old.unlink(missing_ok=True)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m semantic.lexicon_cache", description=__doc__.splitlines()[0]
    )
    parser.add_argument("--dir", type=Path, help="folder of the lexicon files")
    parser.add_argument("--force", action="store_true", help="rebuild even if current")
    args = parser.parse_args(argv)
    from tqdm import tqdm

    wordnet = WordNet()
    try:
        path = lexicon_path(wordnet, args.dir)
        if args.force:
            path.unlink(missing_ok=True)
        elif path.exists():  # current (the name is the key): nothing to do
            print(f"{path} is current ({path.stat().st_size / 2**20:.1f} MiB)")
            return 0
        started = time.perf_counter()
        total = 117659  # synsets of WordNet 3.0 (the bar's scale only)
        with tqdm(total=total, desc="compiling the WordNet lexicon", unit="synset") as bar:

            def progress(n: int) -> None:
                bar.update(n - bar.n)

            lexicon = load_lexicon(wordnet, args.dir, progress=progress)
            bar.update(total - bar.n)
    except (WordNetUnavailableError, LexiconError, OSError) as exc:
        print(f"semantic.lexicon_cache: {exc}", file=sys.stderr)
        return 1
    elapsed = time.perf_counter() - started
    print(f"{path} ({path.stat().st_size / 2**20:.1f} MiB, {elapsed:.1f} s): "
          f"{column_sizes(lexicon)}")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
