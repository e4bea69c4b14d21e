from setuptools import find_packages, setup

package_name = 'hydrodamp_can_bridge'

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
    maintainer='hydrodamp developers',
    maintainer_email='hydrodamp@example.com',
    description="The hydrodamp topic contract from a real machine's CAN bus (python-can, DBC).",
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'can_bridge_node = hydrodamp_can_bridge.can_bridge_node:main',
        ],
    },
)
