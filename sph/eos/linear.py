"""The linear law p = k (rho - rho0) of Müller et al. (2003), eq. 12: the power law with
gamma = 1 and B = k rho0."""

from sph.eos import EOS, contribute_power_law


@EOS.add("linear")
def contribute(b):
    contribute_power_law(b, "linear")
