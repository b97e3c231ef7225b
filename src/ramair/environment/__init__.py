"""The environment a drop flies in, one package below everything that flies: the
atmosphere (`atmosphere`, ISA through ambiance, or a sounding's), the wind sources and
their readers (`wind`: profiles, Wyoming soundings, netCDF and GRIB forecasts — `grib`,
`forecast_cf`), turbulence (`turbulence`, Dryden), the forecast's error model
(`forecast_error`) and the counter-based noise the compiled kernels draw from (`noise`);
`air` holds the Environment the analyses take (ground, atmosphere, wind, geodetic origin).

Imported downward only: nothing here imports the aerodynamics, the dynamics or the
mission.
"""

from ramair.environment.air import Environment, GeodeticPoint

__all__ = ["Environment", "GeodeticPoint"]
