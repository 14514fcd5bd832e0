"""SP7 motion platform: geometry, kinematics and trajectories (everything that does not need
the simulator). ``models/sp7.py`` (the simulation model) imports these as ``sp7.geometry``,
``sp7.kinematics`` and ``sp7.trajectories``: the CLI puts the model file's folder on
``sys.path``, and a package takes precedence over a module of the same name there."""
