from glob import glob

from setuptools import find_packages, setup

package_name = 'hydrodamp_bringup'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='hydrodamp developers',
    maintainer_email='hydrodamp@example.com',
    description="Suite-level tools: the launcher and its suites, the demo, reports, calibration CLI, inspect.",
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'hydrodamp = hydrodamp_bringup.launcher:main',
        ],
    },
)
