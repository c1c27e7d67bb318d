"""Scores as pure functions of daily figures (docs/simulator.md, "Money, carbon and the baselines")."""

from __future__ import annotations

import numpy as np

from rllib_office.sim.scenario import Scenario


def annual_cost_usd(usd_per_day: float | np.ndarray, scenario: Scenario, social_game: bool = True):
    """$/yr = business days x $/day, plus the Social Game's yearly cost for schemes that run it
    (TOU and every RL controller; not Flat)."""
    game = scenario.social_game_usd_per_year if social_game else 0.0
    return scenario.business_days_per_year * np.asarray(usd_per_day) + game


def annual_co2_kg(co2_kg_per_day: float | np.ndarray, scenario: Scenario):
    """kg CO2 / yr = business days x kg CO2 / day."""
    return scenario.business_days_per_year * np.asarray(co2_kg_per_day)
