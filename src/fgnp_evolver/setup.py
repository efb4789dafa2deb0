from glob import glob

from setuptools import find_packages, setup

package_name = 'fgnp_evolver'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/config/experiments', glob('config/experiments/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='FGNP developers',
    maintainer_email='fgnp@example.org',
    description='Evolution of GNP controllers: fitness, GA and evaluation backends.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'evolve = fgnp_evolver.commands.evolve:main',
            'plot = fgnp_evolver.commands.plot:main',
            'bench = fgnp_evolver.commands.bench:main',
            'experiment = fgnp_evolver.commands.experiment:main',
            'soak = fgnp_evolver.commands.soak:main',
            'sensitivity = fgnp_evolver.commands.sensitivity:main',
        ],
    },
)
