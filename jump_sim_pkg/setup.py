from glob import glob

from setuptools import find_packages, setup

package_name = 'jump_sim_pkg'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Jumping robot stack developers',
    maintainer_email='jump-stack@example.com',
    description='MuJoCo two-mass jumping robot simulation, monitor and stack launcher.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'sim_node = jump_sim_pkg.ros.sim_node:main',
            'monitor_node = jump_sim_pkg.ros.monitor_node:main',
            'sweep_node = jump_sim_pkg.ros.sweep_node:main',
            'reference_controller = jump_sim_pkg.ros.reference_controller:main',
            'jump_stack = jump_sim_pkg.cli.main:jump_stack',
            'jumpctl = jump_sim_pkg.cli.main:main',
        ],
    },
)
