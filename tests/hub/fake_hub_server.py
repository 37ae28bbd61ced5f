"""A loopback Hub-API server for the push tests: a TEST DOUBLE, it lives only under ``tests/``.

No installable server accepts ``huggingface_hub`` uploads (see ``docs/hub.md``), so the push half is proven
against this small in-memory implementation of the HTTP surface ``huggingface_hub`` 1.x uses: repo create,
repo info, preupload, the git-LFS batch API with basic PUT + verify, the NDJSON commit API (atomic: a
commit is fully validated before anything is stored), tree / paths-info / refs / branch / tag / commits,
``validate-yaml`` and ``resolve`` (HEAD/GET with Range). The client side stays the real, unpatched
``huggingface_hub``.

It also works as a tripwire: every request is logged with its ``Host`` header, and it answers proxy-style
requests (``CONNECT host:443`` or an absolute URI) with 403 while logging them, so a test that points
``HTTP(S)_PROXY`` at it sees any attempt to reach a non-loopback host such as huggingface.co.

Failure injection: ``server.fail_next(kind, status, count)`` makes the next ``count`` requests of ``kind``
(``"commit"`` or ``"lfs_put"``) answer ``status`` (and, for ``lfs_put``, not store the object); status
``DROP_CONNECTION`` (0) closes the connection with no response instead.
"""

from __future__ import annotations

import base64
import hashlib
import json
import re
import threading
import time
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from urllib.parse import parse_qs, quote, unquote, urlsplit

import yaml

LFS_SUFFIXES = (".safetensors", ".parquet", ".mp4", ".bin", ".pt", ".npz", ".arrow")
"""Files stored through LFS (like the Hub's default ``.gitattributes``); others are regular git blobs."""

DROP_CONNECTION = 0
"""A failure ``status`` that closes the connection without any response, as a server that dies would."""

GITATTRIBUTES = "".join(f"*{s} filter=lfs diff=lfs merge=lfs -text\n" for s in LFS_SUFFIXES).encode()
_REPO_TYPES = {"models": "model", "datasets": "dataset", "spaces": "space"}
_URL_PREFIX = {"model": "", "dataset": "datasets/", "space": "spaces/"}


def git_blob_sha1(content: bytes) -> str:
    """The git blob id of ``content`` (what the Hub reports as ``oid`` / ETag for regular files)."""
    return hashlib.sha1(b"blob %d\0" % len(content) + content).hexdigest()


@dataclass(frozen=True)
class Blob:
    """One file in a commit: its bytes and, for LFS files, the sha256 it is stored under."""

    content: bytes
    lfs_sha256: str | None

    @property
    def etag(self) -> str:
        return self.lfs_sha256 or git_blob_sha1(self.content)


@dataclass
class Commit:
    oid: str
    parent: str | None
    title: str
    files: dict[str, Blob]
    date: str


@dataclass
class Repo:
    repo_type: str
    repo_id: str
    private: bool
    commits: dict[str, Commit] = field(default_factory=dict)
    branches: dict[str, str] = field(default_factory=dict)
    tags: dict[str, str] = field(default_factory=dict)
    lfs: dict[str, bytes] = field(default_factory=dict)

    def resolve(self, rev: str) -> Commit | None:
        oid = self.branches.get(rev) or self.tags.get(rev)
        if oid is None and rev in self.commits:
            oid = rev
        return self.commits.get(oid) if oid else None


class _HTTPError(Exception):
    def __init__(self, status: int, message: str, code: str | None = None, **extra: object):
        super().__init__(message)
        self.status, self.message, self.code, self.extra = status, message, code, extra


class FakeHubServer:
    """In-memory Hub on ``127.0.0.1:<free port>``, served from a daemon thread.

    Attributes:
        url: base URL, e.g. ``http://127.0.0.1:41234``.
        requests: ``(method, host_header, path)`` of every request received, in order.
    """

    def __init__(self) -> None:
        self.repos: dict[tuple[str, str], Repo] = {}
        self.requests: list[tuple[str, str, str]] = []
        self._failures: dict[str, list[int]] = {"commit": [], "lfs_put": []}
        self._lock = threading.RLock()
        self._counter = 0
        self._httpd = ThreadingHTTPServer(("127.0.0.1", 0), _make_handler(self))
        self._httpd.daemon_threads = True
        self.url = f"http://127.0.0.1:{self._httpd.server_address[1]}"
        self._thread = threading.Thread(target=self._httpd.serve_forever, daemon=True)

    def __enter__(self) -> FakeHubServer:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._httpd.shutdown()
        self._httpd.server_close()

    # ----- test controls -----
    def fail_next(self, kind: str, status: int = 500, count: int = 1) -> None:
        """Make the next ``count`` requests of ``kind`` ("commit" or "lfs_put") answer ``status``."""
        with self._lock:
            self._failures[kind] = [status] * count

    def count(self, predicate) -> int:
        """Number of logged requests ``(method, host, path)`` for which ``predicate`` is true."""
        with self._lock:
            return sum(1 for r in self.requests if predicate(*r))

    def repo(self, repo_type: str, repo_id: str) -> Repo:
        return self.repos[(repo_type, repo_id)]

    # ----- internals used by the handler -----
    def _take_failure(self, kind: str) -> int | None:
        with self._lock:
            return self._failures[kind].pop(0) if self._failures[kind] else None

    def _new_commit(self, repo: Repo, parent: Commit | None, title: str, files: dict[str, Blob]) -> Commit:
        with self._lock:
            self._counter += 1
            listing = json.dumps({p: b.etag for p, b in sorted(files.items())})
            seed = f"{parent.oid if parent else ''}|{title}|{listing}|{self._counter}".encode()
            oid = hashlib.sha1(seed).hexdigest()
            date = time.strftime("%Y-%m-%dT%H:%M:%S.000Z", time.gmtime())
            commit = Commit(oid, parent.oid if parent else None, title, files, date)
            repo.commits[oid] = commit
            return commit


def _make_handler(hub: FakeHubServer) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        protocol_version = "HTTP/1.1"

        def log_message(self, format: str, *args: object) -> None:  # noqa: A002 - stdlib signature
            pass

        # ----- plumbing -----
        def _log(self) -> None:
            with hub._lock:
                hub.requests.append((self.command, self.headers.get("Host", ""), self.path))

        def _body(self) -> bytes:
            length = int(self.headers.get("Content-Length") or 0)
            return self.rfile.read(length) if length else b""

        def _send(self, status: int, body: bytes = b"", headers: dict | None = None, head: bool = False):
            self.send_response(status)
            headers = dict(headers or {})
            headers.setdefault("Content-Type", "application/json")
            length = headers.pop("_length", len(body))
            for key, value in headers.items():
                self.send_header(key, str(value))
            self.send_header("Content-Length", str(length))
            self.end_headers()
            if not head:
                self.wfile.write(body)

        def _json(self, status: int, obj: object, headers: dict | None = None) -> None:
            self._send(status, json.dumps(obj).encode(), headers)

        def _dispatch(self) -> None:
            self._log()
            if self.command == "CONNECT" or self.path.startswith(("http://", "https://")):
                self._body()
                self._send(403, b'{"error": "fake hub: no route to non-loopback hosts"}')
                return
            try:
                self._route()
            except _HTTPError as err:
                headers = {"X-Error-Code": err.code} if err.code else {}
                headers["X-Error-Message"] = err.message
                self._json(err.status, {"error": err.message, **err.extra}, headers)

        do_GET = do_POST = do_PUT = do_DELETE = do_HEAD = do_CONNECT = _dispatch  # noqa: N815

        # ----- routing -----
        def _route(self) -> None:
            split = urlsplit(self.path)
            self.query = parse_qs(split.query)
            parts = [unquote(p) for p in split.path.strip("/").split("/")]
            method = self.command
            if parts[:2] == ["api", "whoami-v2"]:
                return self._json(200, {"type": "user", "name": "tester", "auth": {"type": "access_token"}})
            if parts[:2] == ["api", "validate-yaml"] and method == "POST":
                return self._validate_yaml()
            if parts[:3] == ["api", "repos", "create"] and method == "POST":
                return self._create_repo()
            if parts[0] == "api" and len(parts) >= 4 and parts[1] in _REPO_TYPES:
                return self._api(method, _REPO_TYPES[parts[1]], f"{parts[2]}/{parts[3]}", parts[4:])
            if parts[0] in ("lfs-upload", "lfs-verify"):
                return self._lfs_transfer(method, parts)
            repo_type = "model"
            if parts[0] in ("datasets", "spaces"):
                repo_type, parts = _REPO_TYPES[parts[0]], parts[1:]
            if len(parts) >= 5 and parts[2] == "resolve":
                return self._resolve(
                    method, repo_type, f"{parts[0]}/{parts[1]}", parts[3], "/".join(parts[4:])
                )
            if (
                len(parts) >= 5
                and parts[1].endswith(".git")
                and parts[2:] == ["info", "lfs", "objects", "batch"]
            ):
                return self._lfs_batch(repo_type, f"{parts[0]}/{parts[1][: -len('.git')]}")
            raise _HTTPError(404, f"fake hub: no route for {method} {split.path}")

        def _repo(self, repo_type: str, repo_id: str) -> Repo:
            repo = hub.repos.get((repo_type, repo_id))
            if repo is None:
                raise _HTTPError(404, f"Repository Not Found: {repo_type} {repo_id}", "RepoNotFound")
            return repo

        def _commit(self, repo: Repo, rev: str) -> Commit:
            commit = repo.resolve(rev)
            if commit is None:
                raise _HTTPError(404, f"Invalid rev id: {rev}", "RevisionNotFound")
            return commit

        # ----- endpoints -----
        def _validate_yaml(self) -> None:
            content = json.loads(self._body()).get("content", "")
            match = re.match(r"^---\n(.*?)\n---\n", content, re.DOTALL)
            errors = []
            if match is None:
                errors.append({"message": "README.md has no YAML front matter"})
            else:
                try:
                    meta = yaml.safe_load(match.group(1))
                    if not isinstance(meta, dict):
                        errors.append({"message": "YAML front matter is not a mapping"})
                except yaml.YAMLError as err:
                    errors.append({"message": f"invalid YAML: {err}"})
            self._json(400 if errors else 200, {"errors": errors, "warnings": []})

        def _create_repo(self) -> None:
            payload = json.loads(self._body())
            repo_type = payload.get("type") or "model"
            repo_id = (
                f"{payload['organization']}/{payload['name']}"
                if payload.get("organization")
                else payload["name"]
            )
            url = f"{hub.url}/{_URL_PREFIX[repo_type]}{repo_id}"
            with hub._lock:
                if (repo_type, repo_id) in hub.repos:
                    raise _HTTPError(409, "You already created this repo", url=url)
                private = payload.get("private") is True or payload.get("visibility") == "private"
                repo = Repo(repo_type, repo_id, private)
                hub.repos[(repo_type, repo_id)] = repo
                first = hub._new_commit(
                    repo, None, "initial commit", {".gitattributes": Blob(GITATTRIBUTES, None)}
                )
                repo.branches["main"] = first.oid
            self._json(200, {"url": url, "name": repo_id})

        def _api(self, method: str, repo_type: str, repo_id: str, rest: list[str]) -> None:
            repo = self._repo(repo_type, repo_id)
            op = rest[0] if rest else "revision"
            if op == "revision" and method == "GET":
                return self._repo_info(repo, rest[1] if len(rest) > 1 else "main")
            if op == "preupload" and method == "POST":
                return self._preupload(repo, rest[1])
            if op == "commit" and method == "POST":
                return self._create_commit(repo, rest[1])
            if op == "tree" and method == "GET":
                return self._tree(repo, rest[1], "/".join(rest[2:]))
            if op == "paths-info" and method == "POST":
                return self._paths_info(repo, rest[1])
            if op == "refs" and method == "GET":
                return self._refs(repo)
            if op == "commits" and method == "GET":
                return self._commits(repo, rest[1])
            if op == "branch" and method in ("POST", "DELETE"):
                return self._branch(repo, method, rest[1])
            if op == "tag" and method in ("POST", "DELETE"):
                return self._tag(repo, method, rest[1])
            raise _HTTPError(404, f"fake hub: no route for {method} api/.../{op}")

        def _repo_info(self, repo: Repo, rev: str) -> None:
            commit = self._commit(repo, rev)
            self._json(
                200,
                {
                    "id": repo.repo_id,
                    "sha": commit.oid,
                    "private": repo.private,
                    "lastModified": commit.date,
                    "siblings": [{"rfilename": p} for p in sorted(commit.files)],
                    "xetEnabled": False,
                },
            )

        def _preupload(self, repo: Repo, rev: str) -> None:
            commit = repo.resolve(rev)
            out = []
            for entry in json.loads(self._body())["files"]:
                path = entry["path"]
                lfs = path.endswith(LFS_SUFFIXES) or entry["size"] >= 10 * 1024 * 1024
                current = commit.files.get(path) if commit else None
                out.append(
                    {
                        "path": path,
                        "uploadMode": "lfs" if lfs else "regular",
                        "shouldIgnore": False,
                        "oid": current.etag if current else None,
                    }
                )
            self._json(200, {"files": out, "commitOid": commit.oid if commit else None})

        def _lfs_batch(self, repo_type: str, repo_id: str) -> None:
            repo = self._repo(repo_type, repo_id)
            payload = json.loads(self._body())
            objects = []
            for obj in payload["objects"]:
                item = {"oid": obj["oid"], "size": obj["size"]}
                if payload.get("operation") == "upload" and obj["oid"] not in repo.lfs:
                    ref = quote(f"{repo_type}/{repo_id}", safe="")
                    item["actions"] = {
                        "upload": {"href": f"{hub.url}/lfs-upload/{ref}/{obj['oid']}"},
                        "verify": {"href": f"{hub.url}/lfs-verify/{ref}/{obj['oid']}"},
                    }
                objects.append(item)
            body = json.dumps({"transfer": "basic", "objects": objects}).encode()
            self._send(200, body, {"Content-Type": "application/vnd.git-lfs+json"})

        def _lfs_transfer(self, method: str, parts: list[str]) -> None:
            repo_type, repo_id = parts[1].split("/", 1)
            repo, oid = self._repo(repo_type, repo_id), parts[2]
            body = self._body()
            if parts[0] == "lfs-upload" and method == "PUT":
                failure = hub._take_failure("lfs_put")
                if failure == DROP_CONNECTION:
                    self.close_connection = True  # the server "dies": no response at all
                    return None
                if failure is not None:
                    raise _HTTPError(failure, "fake hub: injected LFS upload failure")
                if hashlib.sha256(body).hexdigest() != oid:
                    raise _HTTPError(400, f"LFS body does not hash to {oid}")
                repo.lfs[oid] = body
                return self._send(200, b"")
            if parts[0] == "lfs-verify" and method == "POST":
                if oid not in repo.lfs:
                    raise _HTTPError(404, f"LFS object {oid} not found")
                return self._json(200, {"success": True})
            raise _HTTPError(405, "method not allowed")

        def _create_commit(self, repo: Repo, rev: str) -> None:
            lines = [json.loads(line) for line in self._body().splitlines() if line.strip()]
            failure = hub._take_failure("commit")
            if failure is not None:
                raise _HTTPError(failure, "fake hub: injected commit failure")
            with hub._lock:
                parent = self._commit(repo, rev)
                if rev not in repo.branches:
                    raise _HTTPError(400, f"can only commit to a branch, not {rev!r}", "RevisionNotFound")
                files = dict(parent.files)
                title = "commit"
                # Validate every line before storing anything: a commit is all-or-nothing.
                for line in lines:
                    key, value = line["key"], line["value"]
                    if key == "header":
                        title = value.get("summary") or title
                        if value.get("parentCommit") and value["parentCommit"] != parent.oid:
                            raise _HTTPError(412, "parent commit is not the head of the branch")
                    elif key == "file":
                        files[value["path"]] = Blob(base64.b64decode(value["content"]), None)
                    elif key == "lfsFile":
                        if value["oid"] not in repo.lfs:
                            raise _HTTPError(422, f"LFS object {value['oid']} was never uploaded")
                        files[value["path"]] = Blob(repo.lfs[value["oid"]], value["oid"])
                    elif key == "deletedFile":
                        files.pop(value["path"], None)
                    elif key == "deletedFolder":
                        prefix = value["path"].rstrip("/") + "/"
                        files = {p: b for p, b in files.items() if not p.startswith(prefix)}
                    else:
                        raise _HTTPError(400, f"unsupported commit operation {key!r}")
                commit = hub._new_commit(repo, parent, title, files)
                repo.branches[rev] = commit.oid
            url = f"{hub.url}/{_URL_PREFIX[repo.repo_type]}{repo.repo_id}/commit/{commit.oid}"
            self._json(
                200, {"commitOid": commit.oid, "commitUrl": url, "pullRequestUrl": None, "success": True}
            )

        def _entries(self, commit: Commit, prefix: str, recursive: bool) -> list[dict]:
            prefix = prefix.strip("/")
            base = prefix + "/" if prefix else ""
            files, dirs = [], set()
            for path in sorted(commit.files):
                if not path.startswith(base):
                    continue
                rel = path[len(base) :]
                if "/" in rel:
                    head = rel.split("/")
                    for depth in range(1, len(head) if recursive else 2):
                        dirs.add(base + "/".join(head[:depth]))
                    if not recursive:
                        continue
                files.append(self._file_entry(path, commit.files[path]))
            if prefix and not files and not dirs:
                raise _HTTPError(404, f"{prefix} does not exist", "EntryNotFound")
            tree = [{"type": "directory", "oid": "0" * 40, "size": 0, "path": d} for d in sorted(dirs)]
            return tree + files

        @staticmethod
        def _file_entry(path: str, blob: Blob) -> dict:
            entry = {
                "type": "file",
                "oid": git_blob_sha1(blob.content),
                "size": len(blob.content),
                "path": path,
            }
            if blob.lfs_sha256:
                entry["lfs"] = {"oid": blob.lfs_sha256, "size": len(blob.content), "pointerSize": 134}
            return entry

        def _tree(self, repo: Repo, rev: str, prefix: str) -> None:
            commit = self._commit(repo, rev)
            recursive = self.query.get("recursive", ["false"])[0].lower() in ("1", "true")
            self._json(200, self._entries(commit, prefix, recursive))

        def _paths_info(self, repo: Repo, rev: str) -> None:
            commit = self._commit(repo, rev)
            raw = self._body().decode()
            form = (
                parse_qs(raw)
                if "application/x-www-form-urlencoded" in self.headers.get("Content-Type", "")
                else {}
            )
            paths = form.get("paths") or json.loads(raw or "{}").get("paths", [])
            out = [self._file_entry(p, commit.files[p]) for p in paths if p in commit.files]
            self._json(200, out)

        def _refs(self, repo: Repo) -> None:
            def refs(kind: str, table: dict[str, str]) -> list[dict]:
                return [
                    {"name": n, "ref": f"refs/{kind}/{n}", "targetCommit": o}
                    for n, o in sorted(table.items())
                ]

            self._json(
                200,
                {"branches": refs("heads", repo.branches), "tags": refs("tags", repo.tags), "converts": []},
            )

        def _commits(self, repo: Repo, rev: str) -> None:
            commit, history = self._commit(repo, rev), []
            while commit is not None:
                history.append(
                    {
                        "id": commit.oid,
                        "title": commit.title,
                        "message": "",
                        "authors": [],
                        "date": commit.date,
                    }
                )
                commit = repo.commits.get(commit.parent) if commit.parent else None
            self._json(200, history)

        def _branch(self, repo: Repo, method: str, branch: str) -> None:
            body = self._body()
            with hub._lock:
                if method == "DELETE":
                    if repo.branches.pop(branch, None) is None:
                        raise _HTTPError(404, f"no branch {branch}", "RevisionNotFound")
                    return self._json(200, {})
                if branch in repo.branches:
                    raise _HTTPError(409, f"Reference already exists: {branch}")
                start = json.loads(body or b"{}").get("startingPoint") or "main"
                repo.branches[branch] = self._commit(repo, start).oid
            self._json(200, {})

        def _tag(self, repo: Repo, method: str, name: str) -> None:
            body = self._body()
            with hub._lock:
                if method == "DELETE":
                    if repo.tags.pop(name, None) is None:
                        raise _HTTPError(404, f"no tag {name}", "RevisionNotFound")
                    return self._json(200, {})
                tag = json.loads(body)["tag"]
                if tag in repo.tags:
                    raise _HTTPError(409, f"Tag already exists: {tag}")
                repo.tags[tag] = self._commit(repo, name).oid
            self._json(200, {})

        def _resolve(self, method: str, repo_type: str, repo_id: str, rev: str, path: str) -> None:
            repo = self._repo(repo_type, repo_id)
            commit = self._commit(repo, rev)
            blob = commit.files.get(path)
            if blob is None:
                raise _HTTPError(404, f"Entry not found: {path}", "EntryNotFound")
            data, status = blob.content, 200
            headers = {
                "Content-Type": "application/octet-stream",
                "X-Repo-Commit": commit.oid,
                "ETag": f'"{blob.etag}"',
                "Accept-Ranges": "bytes",
            }
            if blob.lfs_sha256:
                headers["X-Linked-Etag"] = f'"{blob.lfs_sha256}"'
                headers["X-Linked-Size"] = len(data)
            match = re.fullmatch(r"bytes=(\d+)-(\d*)", self.headers.get("Range", ""))
            if match:
                start = int(match.group(1))
                end = int(match.group(2)) if match.group(2) else len(data) - 1
                headers["Content-Range"] = f"bytes {start}-{end}/{len(data)}"
                data, status = data[start : end + 1], 206
            if method == "HEAD":
                headers["_length"] = len(data)
            self._send(status, data, headers, head=method == "HEAD")

    return Handler
