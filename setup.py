"""Package layout: the repository's library/ and fmu/ folders install as acausal.library and
acausal.fmu (see README, "Import names"). Everything else is in pyproject.toml."""
from setuptools import find_packages, setup

MAPPED = {"acausal": "acausal", "acausal.library": "library", "acausal.fmu": "fmu"}

packages, package_dir = [], {}
for name, folder in MAPPED.items():
    package_dir[name] = folder
    packages.append(name)
    packages += [f"{name}.{sub}" for sub in find_packages(folder)]

setup(packages=packages, package_dir=package_dir,
      package_data={"acausal.fmu": ["runtime/*"]}, include_package_data=True)
