from glob import glob

from setuptools import find_packages, setup

package_name = 'fgnp_controller'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['schema/*.json']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/schema', glob(package_name + '/schema/*.json')),
        ('share/' + package_name + '/models', glob('models/*.json')),
        ('share/' + package_name + '/examples', glob('examples/*.json')),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='FGNP developers',
    maintainer_email='fgnp@example.org',
    description='GNP controller with pre-trained Fuzzy-RL processing nodes.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'run = fgnp_controller.controller_node:main',
            'train_behaviour = fgnp_controller.train_behaviour:main',
            'train_pursuit = fgnp_controller.train_behaviour:pursuit_main',
        ],
    },
)
