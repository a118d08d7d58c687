"""Connecting to the Dask scheduler of ``sailopt run --scheduler ADDRESS``, bounded in time.

Dask's own client, pointed at something that is not a Dask scheduler, can wait for minutes (a
listener that never answers) or fail deep inside its protocol code (an HTTP server's first eight
bytes read as a frame length: "Unable to allocate 3.07 EiB"). So before an address is handed to
Dask, :func:`probe_scheduler` opens a plain TCP socket and checks that the peer greets the way a
Dask comm does: on connecting, both ends send a handshake message, one msgpack frame behind an
8-byte little-endian total length, an 8-byte frame count and the frame lengths. Only then is a
:class:`dask.distributed.Client` created, with a timeout, and the scheduler must have a worker.

Every step has a deadline; :data:`CONNECT_BUDGET_S` (12 s) bounds the whole connection, and any
failure at all becomes one :class:`~sailopt.errors.StudyInputError` naming ``--scheduler``
(exit code 2, one line, no traceback). Only ``tcp://`` addresses are supported: sailopt passes no
TLS security settings to Dask, so a ``tls://`` scheduler could not be used anyway."""

from __future__ import annotations

import contextlib
import logging
import socket
import struct
import threading
import time
import unicodedata
from collections.abc import Iterator

from ..errors import StudyInputError

DEFAULT_PORT = 8786
"""Dask's default scheduler port, used when the address names none."""
CONNECT_BUDGET_S = 12.0
"""Longest time (s) that connecting to a scheduler may take, all steps together."""
RESOLVE_TIMEOUT_S = 3.0
"""Longest time (s) for looking the host name up."""
SOCKET_TIMEOUT_S = 3.0
"""Longest time (s) for the TCP connection, and then for the peer's Dask handshake."""
CLIENT_TIMEOUT_S = 5.0
"""Timeout (s) given to Dask's Client once the probe has passed."""
WORKER_WAIT_S = 5.0
"""Longest time (s) to wait for the scheduler to have at least one worker."""
MAX_HANDSHAKE_BYTES = 65536  # a Dask handshake is about 60 bytes
MAX_HANDSHAKE_FRAMES = 16


def _shown(text: str, limit: int = 40) -> str:
    """``text`` safe to print in one line: control and format characters removed, at most
    ``limit`` characters, quoted."""
    clean = "".join(ch for ch in str(text) if unicodedata.category(ch)[0] not in "CZ"
                    or ch == " ")
    return repr(clean if len(clean) <= limit else clean[: limit - 1] + "…")


def _fail(address: str, why: str) -> StudyInputError:
    return StudyInputError(f"--scheduler: {_shown(address)} {why}")


def parse_address(address: str) -> tuple[str, int]:
    """(host, port) of a ``tcp://host:port``, ``host:port`` or ``tcp://[v6]:port`` address (port
    8786 when none is given); anything else is a :class:`StudyInputError`."""
    text = str(address).strip()
    if not text:
        raise StudyInputError("--scheduler: the address is empty (e.g. tcp://host:8786)")
    scheme, sep, rest = text.partition("://")
    if not sep:
        scheme, rest = "tcp", text
    if scheme.lower() != "tcp":
        raise _fail(address, "is not a tcp:// address; sailopt connects to Dask schedulers "
                             "over tcp:// only (e.g. tcp://host:8786)")
    if rest.startswith("["):
        host, bracket, tail = rest[1:].partition("]")
        if not bracket or (tail and not tail.startswith(":")):
            raise _fail(address, "is not an address of the form tcp://host:port")
        port_text = tail[1:]
    elif rest.count(":") == 1:
        host, _, port_text = rest.partition(":")
    elif ":" not in rest:
        host, port_text = rest, ""
    else:
        raise _fail(address, "is not an address of the form tcp://host:port (write IPv6 "
                             "addresses as tcp://[addr]:port)")
    if not host or any(ch.isspace() or ch in "/?#@" for ch in host):
        raise _fail(address, "has no usable host name (e.g. tcp://host:8786)")
    if not port_text:
        return host, DEFAULT_PORT
    if not port_text.isdigit() or not 1 <= int(port_text) <= 65535:
        raise _fail(address, "has no port number from 1 to 65535 (e.g. tcp://host:8786)")
    return host, int(port_text)


def _resolve(host: str, port: int, address: str, timeout_s: float) -> list[tuple]:
    """getaddrinfo in a helper thread, so that a slow name server cannot hold us past the
    deadline (s)."""
    found: list = []
    failure: list[str] = []

    def lookup() -> None:
        try:
            found.extend(socket.getaddrinfo(host, port, type=socket.SOCK_STREAM))
        except (OSError, UnicodeError) as exc:
            failure.append(getattr(exc, "strerror", None) or type(exc).__name__)

    worker = threading.Thread(target=lookup, name="sailopt-resolve", daemon=True)
    worker.start()
    worker.join(max(timeout_s, 0.0))
    if worker.is_alive():
        raise _fail(address, f"cannot be looked up within {timeout_s:.3g} s")
    if failure or not found:
        reason = failure[0] if failure else "no address"
        raise _fail(address, f"cannot be looked up ({_shown(reason, 60)[1:-1]})")
    return found


def _recv_exactly(sock: socket.socket, n: int, deadline: float) -> bytes | None:
    """``n`` bytes from ``sock`` before ``deadline`` (time.monotonic), or None if the peer
    closes or stays silent."""
    data = bytearray()
    while len(data) < n:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return None
        sock.settimeout(remaining)
        try:
            chunk = sock.recv(n - len(data))
        except (TimeoutError, OSError):
            return None
        if not chunk:
            return None
        data += chunk
    return bytes(data)


def is_dask_handshake(message: bytes) -> bool:
    """Whether ``message`` (the bytes after the 8-byte total length) is a Dask comm handshake:
    a frame count, the frame lengths, and frames whose first is a msgpack mapping with the keys
    Dask's handshake carries."""
    if len(message) < 16:
        return False
    (n_frames,) = struct.unpack_from("<Q", message)
    if not 1 <= n_frames <= MAX_HANDSHAKE_FRAMES or len(message) < 8 * (1 + n_frames):
        return False
    lengths = struct.unpack_from(f"<{n_frames}Q", message, 8)
    start = 8 * (1 + n_frames)
    if start + sum(lengths) != len(message):
        return False
    try:
        import msgpack

        first = msgpack.unpackb(message[start:start + lengths[0]], raw=False,
                                strict_map_key=False)
    except Exception:  # noqa: BLE001 - any undecodable frame means "not Dask"
        return False
    return isinstance(first, dict) and ("pickle-protocol" in first or "python" in first)


def probe_scheduler(address: str, deadline: float | None = None) -> str:
    """Check with a raw socket, before Dask sees the address, that a Dask comm answers at
    ``address``; returns the address normalised to ``tcp://host:port``. ``deadline``: a
    ``time.monotonic()`` value (default: :data:`CONNECT_BUDGET_S` from now)."""
    start = time.monotonic()
    deadline = start + CONNECT_BUDGET_S if deadline is None else deadline
    host, port = parse_address(address)
    infos = _resolve(host, port, address, min(RESOLVE_TIMEOUT_S, deadline - time.monotonic()))
    family, kind, proto, _, sockaddr = infos[0]
    sock = socket.socket(family, kind, proto)
    try:
        connect_s = min(SOCKET_TIMEOUT_S, deadline - time.monotonic())
        if connect_s <= 0:
            raise _fail(address, "could not be reached in time")
        sock.settimeout(connect_s)
        try:
            sock.connect(sockaddr)
        except TimeoutError:
            raise _fail(address, f"cannot be reached (no answer within {connect_s:.3g} s)") \
                from None
        except OSError as exc:
            reason = (exc.strerror or type(exc).__name__).lower()
            raise StudyInputError(f"--scheduler: cannot reach {_shown(address)} ({reason})") \
                from None
        greet_by = min(deadline, time.monotonic() + SOCKET_TIMEOUT_S)
        head = _recv_exactly(sock, 8, greet_by)
        if head is None:
            raise _fail(address, f"accepted the connection but sent no Dask handshake within "
                                 f"{SOCKET_TIMEOUT_S:.3g} s; is it a Dask scheduler?")
        (total,) = struct.unpack("<Q", head)
        body = (_recv_exactly(sock, total, greet_by) if 16 <= total <= MAX_HANDSHAKE_BYTES
                else None)
        if body is None or not is_dask_handshake(body):
            raise _fail(address, "answered, but not with Dask's protocol; is it a Dask "
                                 "scheduler (e.g. not its dashboard's HTTP port)?")
    finally:
        with contextlib.suppress(OSError):
            sock.close()
    return f"tcp://[{host}]:{port}" if ":" in host else f"tcp://{host}:{port}"


@contextlib.contextmanager
def _quiet_dask_logs() -> Iterator[None]:
    """Dask logs connection failures itself; sailopt reports them as one line instead."""
    loggers = [logging.getLogger(name) for name in ("distributed", "tornado", "asyncio")]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL + 1)
    try:
        yield
    finally:
        for lg, level in zip(loggers, levels, strict=True):
            lg.setLevel(level)


def _reason(exc: BaseException) -> str:
    text = str(exc).splitlines()[0] if str(exc) else ""
    return type(exc).__name__ + (f": {_shown(text, 60)[1:-1]}" if text else "")


def connect_client(address: str):
    """A :class:`dask.distributed.Client` of the scheduler at ``address`` that has at least one
    worker, within :data:`CONNECT_BUDGET_S`; any failure is a :class:`StudyInputError`."""
    deadline = time.monotonic() + CONNECT_BUDGET_S
    target = probe_scheduler(address, deadline)
    client = None
    with _quiet_dask_logs():
        try:
            from dask.distributed import Client

            timeout_s = max(0.5, min(CLIENT_TIMEOUT_S, deadline - time.monotonic()))
            client = Client(target, timeout=timeout_s)
            wait_s = max(0.5, min(WORKER_WAIT_S, deadline - time.monotonic()))
            try:
                client.wait_for_workers(1, timeout=wait_s)
            except Exception:  # noqa: BLE001 - dask raises TimeoutError or its own types
                raise _fail(address, f"has no workers (waited {wait_s:.3g} s); start some with "
                                     "'dask worker ADDRESS'") from None
        except StudyInputError:
            _close(client)
            raise
        except Exception as exc:  # noqa: BLE001 - whatever Dask raises, the user gets one line
            _close(client)
            raise _fail(address, f"passed the handshake, but a Dask client could not connect "
                                 f"({_reason(exc)})") from None
    return client


def _close(client) -> None:
    if client is not None:
        with contextlib.suppress(Exception):
            client.close(timeout=2)


def check_scheduler(address: str) -> None:
    """Connect to ``address`` and disconnect: run before a study computes anything, so that an
    unusable ``--scheduler`` is reported at once (exit 2), not after the study's first stage."""
    client = connect_client(address)
    with _quiet_dask_logs():
        _close(client)
