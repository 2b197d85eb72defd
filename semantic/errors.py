"""The exception tree of the ``semantic`` package.

User-input problems (unknown words, empty or huge strings, other languages) are *answers*
(``answer_type: none`` with a reason), never exceptions. What is raised here are programming
errors of a client (:class:`InvalidRequest`, mapped to ``result: false`` by the server) and
failures of resources (WordNet files, the database, ConceptNet).
"""

from __future__ import annotations


class SemanticError(Exception):
    """Base class of every error raised by the ``semantic`` package."""


class InvalidRequest(SemanticError, ValueError):  # noqa: N818 - the name the server uses
    """The arguments of a call have the wrong type or shape (a client programming error)."""


class WordNetUnavailableError(SemanticError):
    """No WordNet 3.0 corpus for NLTK was found, or its files cannot be read."""


class LexiconError(SemanticError):
    """A compiled lexicon file is unreadable, of another format, or inconsistent."""


class OntologyStoreError(SemanticError):
    """The ontology collection in MongoDB cannot be read or written."""


class ConceptNetError(SemanticError):
    """ConceptNet failed: base class of the ConceptNet errors."""


class ConceptNetUnavailableError(ConceptNetError):
    """The ConceptNet REST API did not answer usefully (timeouts, 5xx) after the retries."""


class DumpFormatError(ConceptNetError):
    """A ConceptNet assertions dump has a malformed line (file, line number and reason)."""

    def __init__(self, path: str, line: int, reason: str) -> None:
        super().__init__(f"{path}:{line}: {reason}")
        self.path = path
        self.line = line
        self.reason = reason
