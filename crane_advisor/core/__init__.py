"""Core utilities the whole package stands on, none of them about cranes in particular.

Modules
-------
errors
    The exceptions a user can cause (:class:`~crane_advisor.core.errors.InputError`,
    :class:`~crane_advisor.core.errors.SpecError`) and a simulation's failure.
units
    Quantities with units: the bounded grammar of ``"39 ft"``, read with pint (loaded on
    first use), and the constants the package converts with.
formatting
    Numbers for people: rounding as load charts print them, SI or imperial; masses, lengths.
display
    The other quantities for people: forces, moments, speeds, angles, times, pressures, areas.
files
    Output files checked before the work and written atomically; bounded reads.
user_cache
    The user's cache folder (``$XDG_CACHE_HOME/crane-advisor``).
processes
    Worker processes that die with the command that started them.
numerics
    Time-step bounds and the step budget of a simulation.
geometry
    Plane geometry in plain numbers: the support polygon, its tipping lines, the boom's pose.

The layer imports nothing else of the package: every other layer may import it.
"""
