from setuptools import find_packages, setup

package_name = 'hydrodamp_bags'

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
    description="The suite's bags: one reader, one writer, recovery, the MCAP recorder and the player.",
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'recorder = hydrodamp_bags.recorder_node:main',
            'player = hydrodamp_bags.player_node:main',
            'bag_recover = hydrodamp_bags.recovery:main',
        ],
    },
)
