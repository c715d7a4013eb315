#!/usr/bin/env python3
"""Writes the constructed El Arenosillo soundings of this folder (see README.md).

Thermodynamics: US76 lower atmosphere (NOAA-S/T 76-1562, layers to 51 km geopotential) with a
temperature offset dT(H) = dT0 * max(0, 1 - H / 11000 m) in the troposphere, the pressure then
integrated hydrostatically (dp/dH = -p g0 M0 / (R* T), 1 m steps of geopotential height,
trapezoidal in 1/T) from the surface pressure p0. Humidity from a relative-humidity profile
(Bolton 1980 saturation vapour pressure over water), left blank above 15 km as radiosonde
listings do. Wind: speed and direction per level from the piecewise-linear profile of each
season below. Output: the University of Wyoming TEXT:LIST layout (11 columns of 7 characters).
Run from this folder: python3 construct.py
"""
import math

G0, R_STAR, M0 = 9.80665, 8314.32, 28.9644
US76 = [(0, 288.15, -6.5e-3), (11000, 216.65, 0.0), (20000, 216.65, 1.0e-3),
        (32000, 228.65, 2.8e-3), (47000, 270.65, 0.0)]
LEVELS = [0, 150, 300, 500, 750, 1000, 1250, 1500, 2000, 2500, 3000, 3500, 4000, 5000, 6000,
          7000, 8000, 9000, 10000, 10500, 11000, 11500, 12000, 13000, 14000, 15000, 16000,
          17000, 18000, 20000, 22000, 24000, 26000, 28000, 30000, 32000]
# rows with a missing wind (a significant temperature level without wind, as in real listings)
NO_WIND = {1250, 3500, 17000}


def us76_t(h):
    base, t, lapse = [l for l in US76 if l[0] <= h][-1]
    return t + lapse * (h - base)


def interp(profile, h):
    for (h0, v0), (h1, v1) in zip(profile, profile[1:]):
        if h0 <= h <= h1:
            return v0 + (v1 - v0) * (h - h0) / (h1 - h0)
    return profile[-1][1] if h > profile[-1][0] else profile[0][1]


def es_hpa(t_c):
    return 6.112 * math.exp(17.67 * t_c / (t_c + 243.5))


def dewpoint_c(t_c, rh):
    g = math.log(rh / 100.0 * es_hpa(t_c) / 6.112)
    return 243.5 * g / (17.67 - g)


SEASONS = {
    "el_arenosillo.txt": dict(
        title="El Arenosillo (constructed, summer) Observations at 12Z 15 Jul 2026",
        time="260715/1200", dt0=6.0, p0=1015.0,
        rh=[(0, 70), (1500, 60), (3000, 35), (8000, 25), (12000, 15), (15000, 10)],
        # sea breeze from the SW at the surface, westerlies aloft, jet near 11.5 km,
        # summer stratospheric easterlies above 22 km
        speed=[(0, 4.0), (1000, 7.0), (3000, 10.0), (6000, 17.0), (11500, 31.0), (15000, 18.0),
               (20000, 5.0), (24000, 4.0), (28000, 9.0), (32000, 12.0)],
        direction=[(0, 235.0), (1000, 255.0), (3000, 270.0), (11500, 275.0), (20000, 285.0),
                   (22000, 180.0), (24000, 100.0), (32000, 90.0)],
    ),
    "el_arenosillo_winter.txt": dict(
        title="El Arenosillo (constructed, winter) Observations at 12Z 15 Jan 2026",
        time="260115/1200", dt0=-4.0, p0=1020.0,
        rh=[(0, 80), (1500, 70), (3000, 50), (8000, 35), (12000, 20), (15000, 10)],
        # north-westerly surface flow, strong subtropical jet, winter westerlies throughout
        speed=[(0, 6.0), (1000, 10.0), (3000, 16.0), (6000, 27.0), (10500, 48.0),
               (14000, 30.0), (20000, 12.0), (26000, 16.0), (32000, 24.0)],
        direction=[(0, 320.0), (1000, 305.0), (3000, 285.0), (10500, 265.0), (20000, 260.0),
                   (32000, 270.0)],
    ),
    "el_arenosillo_autumn.txt": dict(
        title="El Arenosillo (constructed, autumn) Observations at 12Z 15 Oct 2026",
        time="261015/1200", dt0=2.0, p0=1012.0,
        rh=[(0, 75), (1500, 65), (3000, 55), (8000, 40), (12000, 20), (15000, 10)],
        # easterly "levante" near the surface turning through south to south-westerlies aloft
        speed=[(0, 8.0), (1000, 9.0), (2500, 6.0), (5000, 14.0), (11000, 26.0), (15000, 15.0),
               (20000, 6.0), (26000, 5.0), (32000, 8.0)],
        direction=[(0, 90.0), (1000, 110.0), (2500, 170.0), (5000, 215.0), (11000, 235.0),
                   (20000, 250.0), (26000, 200.0), (32000, 120.0)],
    ),
}


def temperature(h, dt0):
    return us76_t(h) + dt0 * max(0.0, 1.0 - h / 11000.0)


def write(name, s):
    # hydrostatic pressure at every level, 1 m steps
    pressure = {}
    p, h = s["p0"] * 100.0, 0
    top = LEVELS[-1]
    while True:
        if h in LEVELS:
            pressure[h] = p
        if h >= top:
            break
        t0, t1 = temperature(h, s["dt0"]), temperature(h + 1, s["dt0"])
        p *= math.exp(-G0 * M0 / R_STAR * 0.5 * (1 / t0 + 1 / t1))
        h += 1
    lines = ["<HTML>", '<BODY BGCOLOR="white">', f"<H2>{s['title']}</H2>", "<PRE>",
             "-" * 77,
             "   PRES   HGHT   TEMP   DWPT   RELH   MIXR   DRCT   SKNT   THTA   THTE   THTV",
             "    hPa     m      C      C      %    g/kg    deg   knot     K      K      K ",
             "-" * 77]
    for h in LEVELS:
        p_hpa = pressure[h] / 100.0
        t_k = temperature(h, s["dt0"])
        t_c = t_k - 273.15
        theta = t_k * (1000.0 / p_hpa) ** 0.2857
        row = f"{p_hpa:7.1f}{h:7d}{t_c:7.1f}"
        if h <= 15000:
            rh = interp(s["rh"], h)
            td = dewpoint_c(t_c, rh)
            e = es_hpa(td)
            r = 0.622 * e / (p_hpa - e)
            thte = theta * math.exp(2.5e6 * r / (1004.0 * t_k))
            thtv = theta * (1.0 + 0.61 * r)
            hum = f"{td:7.1f}{rh:7.0f}{1000 * r:7.2f}"
        else:
            hum, thte, thtv = " " * 21, None, None
        if h in NO_WIND:
            wind = " " * 14
        else:
            drct = round(interp(s["direction"], h)) % 360
            sknt = round(interp(s["speed"], h) * 3600.0 / 1852.0)
            wind = f"{drct:7d}{sknt:7d}"
        tail = f"{theta:7.1f}" + (f"{thte:7.1f}{thtv:7.1f}" if thte else " " * 14)
        lines.append(row + hum + wind + tail)
    lines.append("</PRE><H3>Station information and sounding indices</H3><PRE>")
    for key, value in [("Station identifier", "ARNO"), ("Station number", "00000"),
                       ("Observation time", s["time"]), ("Station latitude", "37.10"),
                       ("Station longitude", "-6.73"), ("Station elevation", "0.0")]:
        lines.append(f"{key:>43}: {value}")
    lines += ["</PRE>", "</BODY></HTML>"]
    with open(name, "w") as f:
        f.write("\n".join(lines) + "\n")


for file_name, season in SEASONS.items():
    write(file_name, season)
