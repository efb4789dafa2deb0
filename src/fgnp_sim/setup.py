from glob import glob

from setuptools import find_packages, setup

package_name = 'fgnp_sim'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='FGNP developers',
    maintainer_email='fgnp@example.org',
    description='MiroSot field simulator (pymunk) with a ROS 2 node.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'sim = fgnp_sim.sim_node:main',
            'record = fgnp_sim.record_node:main',
            'live_view = fgnp_sim.live_view_node:main',
            'recover = fgnp_sim.recover_command:main',
        ],
    },
)
