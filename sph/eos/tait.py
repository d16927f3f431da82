"""The Tait equation p = B ((rho/rho0)^7 - 1), B = rho0 c0^2 / 7 (Monaghan 1994, after
Batchelor 1967): a weakly-compressible fluid whose density varies by about (U / c0)^2."""

from sph.eos import EOS, contribute_power_law


@EOS.add("tait")
def contribute(b):
    contribute_power_law(b, "tait")
