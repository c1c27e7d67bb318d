"""A building's day log: the format the advisor reads (docs/deploy.md), and its checks.

One row per working day, in date order:
- `date`: the day, YYYY-MM-DD (strictly increasing: no day twice, none out of order);
- `points_08` .. `points_17`: the 10 hourly points deployed that day (08:00 to 18:00), in
  [0, points_max];
- `kwh_08` .. `kwh_17`: the office's metered kWh in each of those hours (the whole office, as
  its bill counts it), finite and not negative;
- `price_08` .. `price_17`: the day's tariff in $/kWh, needed where the office's tariff changes by
  day (a real-time-price office); on a fixed-tariff office they may be left out, and where given
  they must be that tariff.
CSV (`.csv`) or Parquet (`.parquet`). A bad row is refused in one line naming the file, the row
(1 is the first day under the header) and the column, before anything is changed. A CSV log is
read with the standard library's `csv` (every cell a string, parsed by `float`), so the daily
command loads no pandas; Parquet is read by pandas.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from datetime import date as Date
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from rllib_office.errors import ConfigError
from rllib_office.sim.scenario import HOURS, Scenario

if TYPE_CHECKING:
    import pandas as pd

CLOCK_HOURS = tuple(range(8, 8 + HOURS))  # hour index 0..9 is 08:00..17:00 (docs/simulator.md)
DATE = "date"
POINTS = tuple(f"points_{h:02d}" for h in CLOCK_HOURS)
KWH = tuple(f"kwh_{h:02d}" for h in CLOCK_HOURS)
PRICES = tuple(f"price_{h:02d}" for h in CLOCK_HOURS)
COLUMNS = (DATE, *POINTS, *KWH, *PRICES)
PRICE_MATCH = 1e-9  # a logged price equals the office's tariff within this ($/kWh; CSV rounding)


@dataclass(frozen=True)
class MeterDays:
    """Days of a log, checked: dates (ISO strings) and (N, 10) points, kWh and prices."""

    dates: tuple[str, ...]
    points: np.ndarray
    kwh: np.ndarray
    prices: np.ndarray

    def __len__(self) -> int:
        return len(self.dates)

    @classmethod
    def empty(cls) -> MeterDays:
        z = np.zeros((0, HOURS))
        return cls((), z, z.copy(), z.copy())

    def rows(self, start: int, stop: int | None = None) -> MeterDays:
        s = slice(start, stop)
        return MeterDays(self.dates[s], self.points[s], self.kwh[s], self.prices[s])

    def plus(self, other: MeterDays) -> MeterDays:
        return MeterDays(
            self.dates + other.dates,
            np.concatenate([self.points, other.points]),
            np.concatenate([self.kwh, other.kwh]),
            np.concatenate([self.prices, other.prices]),
        )

    def frame(self) -> pd.DataFrame:
        """The days as a log table (COLUMNS), e.g. to write a log file."""
        import pandas as pd

        data: dict[str, Any] = {DATE: list(self.dates)}
        for cols, values in ((POINTS, self.points), (KWH, self.kwh), (PRICES, self.prices)):
            data.update({c: values[:, i] for i, c in enumerate(cols)})
        return pd.DataFrame(data, columns=list(COLUMNS))


def write_day_log(days: MeterDays, path: str | Path) -> None:
    """A log file of `days` (CSV or Parquet by the suffix), floats written exactly (repr)."""
    path = Path(path)
    frame = days.frame()
    if path.suffix == ".parquet":
        frame.to_parquet(path, index=False)
    else:
        frame.to_csv(path, index=False)


Table = Mapping[str, Sequence[Any]]  # column -> its cells, row by row (all columns as long)


def _raw(path: Path) -> Table:
    """The file's cells by column: a CSV's as strings (`csv`), a Parquet file's as pandas reads them."""
    if not path.is_file():
        raise ConfigError(f"{path}: no such log file")
    if path.suffix == ".parquet":
        import pandas as pd

        try:
            return pd.read_parquet(path).to_dict("list")
        except Exception as exc:  # a damaged file: pyarrow's own error, in one line
            raise ConfigError(f"{path}: not a readable Parquet file ({type(exc).__name__}: {exc})") from None
    if path.suffix != ".csv":
        raise ConfigError(f"{path}: a day log is a .csv or .parquet file")
    try:
        with path.open(newline="", encoding="utf-8-sig") as f:
            rows = [r for r in csv.reader(f, skipinitialspace=True) if r]  # a blank line is no day
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise ConfigError(f"{path}: not a readable CSV file ({type(exc).__name__}: {exc})") from None
    if not rows:
        raise ConfigError(f"{path}: not a readable CSV file (empty: no header line)")
    header, body = rows[0], rows[1:]
    named = set()
    for name in header:
        if name in named:
            raise ConfigError(f"{path}: column {name}: named twice in the header (one column each)")
        named.add(name)
    table: dict[str, list[Any]] = {name: [] for name in header}
    for i, cells in enumerate(body, start=1):
        if len(cells) > len(header):
            raise ConfigError(f"{path}: row {i}: {len(cells)} cells under a header of {len(header)} columns")
        for name, cell in zip(header, [*cells, *[None] * (len(header) - len(cells))], strict=True):
            table[name].append(cell)  # a short row's missing cells are empty (None)
    return table


def _number(cell: Any) -> float | None:
    """A cell as a float; None for an empty one; raises ValueError for anything else."""
    if cell is None or (isinstance(cell, float) and math.isnan(cell)):
        return None
    if isinstance(cell, str):
        cell = cell.strip()
        if not cell:
            return None
    if isinstance(cell, bool):
        raise ValueError
    return float(cell)


def read_day_log(path: str | Path, scenario: Scenario) -> MeterDays:
    """The log file's days, every cell checked against the office (see the module doc)."""
    path = Path(path)
    return check_day_log(_raw(path), path, scenario)


def check_day_log(raw: Table, path: str | Path, scenario: Scenario) -> MeterDays:
    """Days given as a table of the log's columns (column -> cells: a file's, or a request's
    rows), checked; errors name `path` (the file, or where the rows came from), the row and the
    column."""
    rtp = scenario.tariffs is not None
    needed = (DATE, *POINTS, *KWH, *(PRICES if rtp else ()))
    for column in needed:
        if column not in raw:
            what = (
                f"missing: office {scenario.name!r} has a tariff that changes by day: each day needs its 10 prices"
                if column in PRICES
                else "missing (a day log has date, points_08..points_17, kwh_08..kwh_17 and price_08..price_17)"
            )
            raise ConfigError(f"{path}: column {column}: {what}")
    unknown = sorted(set(raw) - set(COLUMNS))
    if unknown:
        raise ConfigError(f"{path}: column {unknown[0]}: not a day log column (allowed: {', '.join(COLUMNS)})")
    has_prices = [c for c in PRICES if c in raw]
    if has_prices and len(has_prices) < HOURS:
        missing = next(c for c in PRICES if c not in raw)
        raise ConfigError(f"{path}: column {missing}: missing (prices are all 10 hours or none)")
    n = len(raw[DATE])
    points, kwh, prices = np.zeros((n, HOURS)), np.zeros((n, HOURS)), np.zeros((n, HOURS))
    dates: list[str] = []
    seen: dict[str, int] = {}
    cells = raw
    pmax = scenario.points_max
    fixed = None if rtp else np.asarray(scenario.tariff, np.float64)
    for i in range(n):
        row = i + 1
        where = f"{path}: row {row}, column"
        day = _date(cells[DATE][i], f"{where} {DATE}")
        if day in seen:
            raise ConfigError(f"{where} {DATE}: {day} repeats row {seen[day]} (one row per day)")
        if dates and day < dates[-1]:
            raise ConfigError(f"{where} {DATE}: {day} comes before row {row - 1}'s {dates[-1]} (dates must increase)")
        seen[day] = row
        dates.append(day)
        for h in range(HOURS):
            p = _cell(cells[POINTS[h]][i], f"{where} {POINTS[h]}", "points")
            if not 0.0 <= p <= pmax:
                raise ConfigError(f"{where} {POINTS[h]}: {p!r} points is outside [0, {pmax:g}]")
            points[i, h] = p
            e = _cell(cells[KWH[h]][i], f"{where} {KWH[h]}", "kWh")
            if e < 0:
                raise ConfigError(f"{where} {KWH[h]}: {e!r} kWh is negative (a meter reading is 0 or more)")
            kwh[i, h] = e
            if has_prices:
                g = _cell(cells[PRICES[h]][i], f"{where} {PRICES[h]}", "price", rtp)
                if g is None:  # a fixed-tariff office's empty price: its tariff
                    g = float(fixed[h])
                if g < 0:
                    raise ConfigError(f"{where} {PRICES[h]}: {g!r} $/kWh is negative")
                if fixed is not None and abs(g - fixed[h]) > PRICE_MATCH:
                    raise ConfigError(
                        f"{where} {PRICES[h]}: {g!r} $/kWh is not the fixed tariff of office {scenario.name!r} "
                        f"({fixed[h]:g}); leave the prices out or give that tariff"
                    )
                prices[i, h] = g
            else:
                prices[i, h] = fixed[h]
    return MeterDays(tuple(dates), points, kwh, prices)


def _date(cell: Any, where: str) -> str:
    if isinstance(cell, Date):  # a Parquet date or timestamp (pandas' Timestamp is a datetime)
        return cell.strftime("%Y-%m-%d")
    text = "" if cell is None else str(cell).strip()
    if not text:
        raise ConfigError(f"{where}: missing (a date, YYYY-MM-DD)")
    try:
        return Date.fromisoformat(text).isoformat()
    except ValueError:
        raise ConfigError(f"{where}: {text!r} is not a date (YYYY-MM-DD)") from None


def _cell(cell: Any, where: str, what: str, required: bool = True) -> float | None:
    """A numeric cell: missing (an empty hour) or not a finite number is refused."""
    try:
        value = _number(cell)
    except (TypeError, ValueError):
        raise ConfigError(f"{where}: {str(cell)!r} is not a number ({what})") from None
    if value is None:
        if not required:
            return None
        raise ConfigError(f"{where}: missing hour (an empty {what} cell)")
    if not math.isfinite(value):
        raise ConfigError(f"{where}: {value!r} is not a finite number ({what})")
    return value


def tomorrow_tariff(prices: list[float] | None, scenario: Scenario, source: str = "--prices") -> np.ndarray:
    """Tomorrow's tariff: the given 10 prices (required where the tariff changes by day), or the
    office's fixed tariff."""
    if prices is None:
        if scenario.tariffs is not None:
            raise ConfigError(
                f"{source}: office {scenario.name!r} has a tariff that changes by day: give tomorrow's 10 prices"
            )
        return np.asarray(scenario.tariff, np.float64).copy()
    g = np.asarray(prices, np.float64)
    if g.shape != (HOURS,) or not np.isfinite(g).all() or (g < 0).any():
        raise ConfigError(f"{source}: 10 finite prices >= 0 in $/kWh, 08:00 to 17:00 (got {list(prices)})")
    if scenario.tariffs is None and np.abs(g - scenario.tariff).max() > PRICE_MATCH:
        raise ConfigError(f"{source}: office {scenario.name!r} has one fixed tariff {list(scenario.tariff)}")
    return g


def catalogue_profiles(prices: np.ndarray, scenario: Scenario, path: str | Path, first_row: int = 1) -> np.ndarray:
    """Each day's index in the office's tariff catalogue (0 for a fixed tariff). The controllers
    of a real-time-price office keep their days by profile (the ensemble bills a day by it, a
    contextual search searches per profile), so a day whose prices are none of them is refused."""
    prices = np.atleast_2d(np.asarray(prices, np.float64))
    if scenario.tariffs is None:
        return np.zeros(len(prices), np.int64)
    catalogue = scenario.tariff_catalogue
    gap = np.abs(prices[:, None, :] - catalogue[None, :, :]).max(axis=2)  # (N, K)
    found = gap.min(axis=1) <= PRICE_MATCH
    if not found.all():
        row = int(np.flatnonzero(~found)[0])
        raise ConfigError(
            f"{path}: row {first_row + row}, column {PRICES[0]}..{PRICES[-1]}: {prices[row].tolist()} is none of "
            f"the {len(catalogue)} tariff profiles of office {scenario.name!r} (its controllers learn per profile)"
        )
    return gap.argmin(axis=1).astype(np.int64)
