"""The job store: every job and every event it emitted, in SQLite, so nothing is lost on restart."""

from __future__ import annotations

import sqlite3
from datetime import UTC, datetime
from pathlib import Path

from schemas.jobs import TERMINAL_STATES, JobEvent, JobStatus

_SCHEMA = """
CREATE TABLE IF NOT EXISTS jobs (
    job_id TEXT PRIMARY KEY,
    created_at TEXT NOT NULL,
    state TEXT NOT NULL,
    body TEXT NOT NULL
);
CREATE INDEX IF NOT EXISTS jobs_state ON jobs(state, created_at);
CREATE TABLE IF NOT EXISTS events (
    job_id TEXT NOT NULL,
    seq INTEGER NOT NULL,
    body TEXT NOT NULL,
    PRIMARY KEY (job_id, seq)
);
"""


def utcnow() -> datetime:
    return datetime.now(UTC)


class JobStore:
    def __init__(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        self._db = sqlite3.connect(path, isolation_level=None, check_same_thread=False)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=NORMAL")
        self._db.executescript(_SCHEMA)

    def save(self, job: JobStatus) -> None:
        self._db.execute(
            "INSERT INTO jobs(job_id, created_at, state, body) VALUES (?, ?, ?, ?) "
            "ON CONFLICT(job_id) DO UPDATE SET state=excluded.state, body=excluded.body",
            (job.job_id, job.created_at.isoformat(), job.state, job.model_dump_json()),
        )

    def get(self, job_id: str) -> JobStatus | None:
        row = self._db.execute("SELECT body FROM jobs WHERE job_id = ?", (job_id,)).fetchone()
        return JobStatus.model_validate_json(row[0]) if row else None

    def in_state(self, *states: str) -> list[JobStatus]:
        marks = ",".join("?" * len(states))
        rows = self._db.execute(
            f"SELECT body FROM jobs WHERE state IN ({marks}) ORDER BY created_at", states
        ).fetchall()
        return [JobStatus.model_validate_json(r[0]) for r in rows]

    def recent(self, limit: int = 50) -> list[JobStatus]:
        rows = self._db.execute("SELECT body FROM jobs ORDER BY created_at DESC LIMIT ?", (limit,)).fetchall()
        return [JobStatus.model_validate_json(r[0]) for r in rows]

    def count_active(self) -> int:
        marks = ",".join("?" * len(TERMINAL_STATES))
        return self._db.execute(f"SELECT COUNT(*) FROM jobs WHERE state NOT IN ({marks})",
                                tuple(TERMINAL_STATES)).fetchone()[0]

    def add_event(self, event: JobEvent) -> None:
        self._db.execute("INSERT INTO events(job_id, seq, body) VALUES (?, ?, ?)",
                         (event.job_id, event.seq, event.model_dump_json()))

    def events(self, job_id: str, after_seq: int = -1) -> list[JobEvent]:
        rows = self._db.execute("SELECT body FROM events WHERE job_id = ? AND seq > ? ORDER BY seq",
                                (job_id, after_seq)).fetchall()
        return [JobEvent.model_validate_json(r[0]) for r in rows]

    def close(self) -> None:
        self._db.close()
