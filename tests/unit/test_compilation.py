"""A first run says that numba is compiling (once), and counts the seconds it spends on it."""

from numba import njit

from sph_mpi import compilation


def test_the_first_compilation_is_announced_once_and_timed():
    said = []
    compilation.announce(said.append)
    before = compilation.seconds()

    @njit  # not cached: compiled here, whatever the cache holds
    def twice(x):
        return 2 * x

    assert twice(3) == 6 and twice(1.5) == 3.0  # two compilations, one notice
    assert len(said) == 1 and said[0].startswith("compiling the numba kernels for this machine"), said
    assert compilation.cache_location() in said[0]
    assert compilation.seconds() > before


def test_nothing_is_said_when_nothing_is_compiled():
    said = []

    @njit
    def once(x):
        return x + 1

    once(1)  # compiled before the announcement is asked for
    compilation.announce(said.append)
    once(2)
    assert said == []
    compilation.announce(None)
