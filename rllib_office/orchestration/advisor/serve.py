"""The advisor over HTTP: a Ray Serve app on a state folder (`rllib-office serve STATE_DIR`).

- `POST /day?prices=P0,...,P9`: a day of the meter log as a JSON object of the log's columns
  (control.meter_log: `date`, `points_08`.. , `kwh_08`.. , `price_08`..; or a list of such
  objects), checked, appended and saved as `rllib-office advise` appends a log's new days; the
  answer is tomorrow's advice. `prices` is tomorrow's tariff (needed where it changes by day).
- `GET /advice?prices=...`: tomorrow's advice on the state as it stands.
Each request runs the same routine as the command (`advise.Advisor` on the folder: nothing is
kept between requests but the folder), one request at a time (one replica, one ongoing
request: the folder has one writer). A bad day is a 400 with the command's one-line error, and
nothing is written.

Access: Serve's HTTP proxy is bound to 127.0.0.1 only (`HOST`), and every request must carry
`Authorization: Bearer TOKEN`; the token comes from where the compose cluster and `submit` take
Ray's (`--token-file`, `$RAY_AUTH_TOKEN`, `$RAY_AUTH_TOKEN_PATH`, `~/.ray/auth_token`); with none
the app is not served. A missing or wrong token is a 401, compared in constant time.
"""

from __future__ import annotations

import hmac
import json
import os
from pathlib import Path
from typing import Any

import pandas as pd
from ray import serve
from starlette.requests import Request
from starlette.responses import JSONResponse

from rllib_office.errors import ConfigError

HOST = "127.0.0.1"  # the only interface Serve listens on
APP_NAME = "rllib-office-advisor"
DEFAULT_TOKEN_FILE = Path.home() / ".ray" / "auth_token"


def serve_token(token_file: Path | None, environ: dict[str, str] | None = None) -> str:
    """The token requests must carry (see the module doc); none found is refused."""
    env = os.environ if environ is None else environ
    if token_file is not None:
        if not token_file.is_file():
            raise ConfigError(f"--token-file: {str(token_file)!r} does not exist")
        token = token_file.read_text().strip()
    elif env.get("RAY_AUTH_TOKEN"):
        token = env["RAY_AUTH_TOKEN"].strip()
    elif env.get("RAY_AUTH_TOKEN_PATH") and Path(env["RAY_AUTH_TOKEN_PATH"]).is_file():
        token = Path(env["RAY_AUTH_TOKEN_PATH"]).read_text().strip()
    elif DEFAULT_TOKEN_FILE.is_file():
        token = DEFAULT_TOKEN_FILE.read_text().strip()
    else:
        raise ConfigError(
            "serve: no token: give --token-file, or set RAY_AUTH_TOKEN (e.g. "
            "`export RAY_AUTH_TOKEN=$(python -c 'import secrets; print(secrets.token_hex(32))')`)"
        )
    if len(token) < 16:
        raise ConfigError("serve: the token is shorter than 16 characters; use a long random one")
    return token


def _prices(request: Request) -> list[float] | None:
    raw = request.query_params.get("prices")
    if raw is None:
        return None
    try:
        return [float(x) for x in raw.split(",")]
    except ValueError:
        raise ConfigError(f"prices: 10 comma-separated numbers in $/kWh (got {raw!r})") from None


@serve.deployment(num_replicas=1, max_ongoing_requests=1, ray_actor_options={"num_cpus": 0})
class AdvisorApp:
    """The routes of the module doc, on one state folder."""

    def __init__(self, folder: str, token: str) -> None:
        self.folder = folder
        self._token = token.encode()

    def _authorized(self, request: Request) -> bool:
        header = request.headers.get("authorization", "")
        scheme, _, given = header.partition(" ")
        return scheme.lower() == "bearer" and hmac.compare_digest(given.strip().encode(), self._token)

    async def __call__(self, request: Request) -> JSONResponse:
        if not self._authorized(request):
            return JSONResponse({"error": "missing or wrong token (Authorization: Bearer TOKEN)"}, status_code=401)
        route = (request.method, request.url.path.rstrip("/"))
        try:
            if route == ("GET", "/advice"):
                return JSONResponse(self._advise(None, _prices(request)))
            if route == ("POST", "/day"):
                try:
                    body = json.loads(await request.body())
                except ValueError:
                    raise ConfigError("POST /day: the body is not JSON (an object of the log's columns)") from None
                return JSONResponse(self._advise(body, _prices(request)))
        except ConfigError as exc:
            return JSONResponse({"error": str(exc)}, status_code=400)
        return JSONResponse({"error": "routes: GET /advice, POST /day"}, status_code=404)

    def _advise(self, body: Any, prices: list[float] | None) -> dict[str, Any]:
        from rllib_office.control.meter_log import check_day_log
        from rllib_office.orchestration.advisor.advise import Advisor

        advisor = Advisor(self.folder)
        tariff, profile = advisor.tomorrow(prices)
        if body is not None:
            rows = body if isinstance(body, list) else [body]
            if not rows or not all(isinstance(r, dict) for r in rows):
                raise ConfigError("POST /day: the body is an object of the log's columns, or a list of them")
            days = check_day_log(pd.DataFrame(rows).to_dict("list"), "POST /day", advisor.scenario)
            if advisor.accept(days, "POST /day"):
                advisor.save()
        return advisor.advise(tariff, profile).as_dict()


def start_advisor(folder: str | Path, token: str, port: int) -> None:
    """The app on the running Ray, its HTTP proxy on 127.0.0.1:`port` only."""
    from rllib_office.orchestration.advisor.advise import Advisor

    Advisor(folder)  # a folder that cannot advise fails here, in one line, before Serve starts
    serve.start(http_options={"host": HOST, "port": int(port)})
    serve.run(AdvisorApp.bind(str(Path(folder).resolve()), token), name=APP_NAME, route_prefix="/")
