from setuptools import find_packages, setup

package_name = 'jump_stack_pkg'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Jumping robot stack developers',
    maintainer_email='jump-stack@example.com',
    description='The jump stack\'s wire contract, node runtime, diagnostics and clients.',
    license='Apache-2.0',
)
