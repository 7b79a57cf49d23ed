from glob import glob

from setuptools import find_packages, setup

package_name = 'pm_dynamics'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*', 'bench']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools', 'numpy', 'PyYAML'],
    extras_require={'report': ['matplotlib']},
    zip_safe=True,
    maintainer='pm_dynamics maintainers',
    maintainer_email='maintainers@pm-dynamics.invalid',
    description='Feedforward inverse dynamics of parallel manipulators (classical and improved limb models).',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'pm_dynamics_node = pm_dynamics.ros.node:main',
            'pm_dynamics_demo_trajectory = pm_dynamics.ros.demo_publisher:main',
            'pm-dynamics = pm_dynamics.cli:main',
        ],
    },
)
