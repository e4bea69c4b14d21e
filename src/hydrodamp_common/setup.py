from glob import glob

from setuptools import find_packages, setup

package_name = 'hydrodamp_common'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        # machine descriptions, plans, schedules, cycles, DBC: config_files.config_dir() finds them here
        # on an install without the source tree (ros2 run on an ECU PC)
        ('share/' + package_name + '/config', glob('../../config/*.yaml') + glob('../../config/*.dbc')
         + glob('../../config/*.json')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='hydrodamp developers',
    maintainer_email='hydrodamp@example.com',
    description="What every hydrodamp package shares: machine description, physics laws, errors, ROS runtime.",
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={'console_scripts': []},
)
