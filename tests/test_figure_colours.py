"""The figures' colours stay apart for colour-blind readers (issue 29).

Each colour is passed through colorspacious's simulation of a full (severity 100)
deuteranopia, protanopia and tritanopia (Machado et al. 2009), and every pair is compared
by its distance in CAM02-UCS (Luo et al. 2006; about 1 is a just noticeable difference).
Measured with colorspacious 1.1.2 (the smallest distance over the three simulations, and
the pair that has it):

- the series cycle, 7 colours: today's (tab10's first 7) 1.6, protanopia, tab:orange /
  tab:green; now (Okabe-Ito) 11.0, tritanopia, orange / reddish purple;
- the stability map's 6 categories: today's 11.7, protanopia, green / orange; now 13.2,
  tritanopia, yellow / the light grey of "not run";
- the maps' ends, stable / unstable: today's 14.8, deuteranopia, green / red; now 49.1,
  protanopia, blue / vermillion.

The bounds below sit just under the new palette's minimum, above today's.
"""

import itertools

import numpy as np
import pytest
from colorspacious import cspace_convert, deltaE
from matplotlib.colors import to_rgb

from sphshock.figures import style

DEFICIENCIES = ("deuteranomaly", "protanomaly", "tritanomaly")
SERIES_BOUND = 10.5  # the new cycle's least distance is 11.0
STATUS_BOUND = 13.0  # the map categories' least distance is 13.2
ENDS_BOUND = 45.0  # stable against unstable: 49.1

# today's palettes before issue 29: matplotlib's tab10 cycle, the map's green and red
TAB10 = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2")
OLD_STATUS = ("#27ae60", "#f39c12", "#c0392b", "#8e44ad", "#95a5a6", "#ececec")
OLD_ENDS = ("#27ae60", "#c0392b")


def seen_with(color, deficiency: str) -> np.ndarray:
    """`color` as sRGB (0..1) as a reader with a full `deficiency` sees it."""
    space = {"name": "sRGB1+CVD", "cvd_type": deficiency, "severity": 100}
    return np.clip(cspace_convert(to_rgb(color), space, "sRGB1"), 0, 1)


def least_distance(colors) -> tuple[float, str, str, str]:
    """The smallest CAM02-UCS distance between two of `colors` under any deficiency, with
    the deficiency and the pair."""
    found = []
    for deficiency in DEFICIENCIES:
        seen = {c: seen_with(c, deficiency) for c in colors}
        for a, b in itertools.combinations(colors, 2):
            distance = float(deltaE(seen[a], seen[b], input_space="sRGB1"))
            found.append((distance, deficiency, a, b))
    return min(found)


def test_the_measure_tells_todays_palettes_from_the_new():
    """The check has teeth: today's palettes fall below the bounds that the new one passes."""
    assert least_distance(TAB10)[0] < SERIES_BOUND
    assert least_distance(OLD_STATUS)[0] < STATUS_BOUND
    assert least_distance(OLD_ENDS)[0] < ENDS_BOUND
    assert least_distance(("#000000", "#ffffff"))[0] > 90  # the distance's scale


# Broken once: SERIES_COLORS set to tab10's first seven (TAB10) and STATUS_COLORS to the old
# green / orange / red / purple / grey. Printed:
#   AssertionError: (1.6013783992810338, 'protanomaly', '#ff7f0e', '#2ca02c')
#   AssertionError: (11.662658162326482, 'protanomaly', '#27ae60', '#f39c12')
def test_every_pair_of_series_colours_stays_apart():
    found = least_distance(style.SERIES_COLORS)
    assert found[0] > SERIES_BOUND, found


def test_the_stability_maps_categories_and_ends_stay_apart():
    found = least_distance(tuple(style.STATUS_COLORS.values()))
    assert found[0] > STATUS_BOUND, found
    ends = least_distance((style.STATUS_COLORS["stable"], style.STATUS_COLORS["unstable"]))
    assert ends[0] > ENDS_BOUND, ends


@pytest.mark.parametrize("k", range(1, 12))
def test_series_differ_without_colour(k):
    """Any two of the first twelve series differ in marker or line style, not only colour."""
    for j in range(k):
        a, b = style.series(j), style.series(k)
        assert (a["marker"], a["linestyle"]) != (b["marker"], b["linestyle"]), (j, k)
