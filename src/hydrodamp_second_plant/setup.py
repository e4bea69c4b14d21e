from setuptools import find_packages, setup

package_name = 'hydrodamp_second_plant'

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
    description="A boom of another structure than the suite's models, to prove the suite on a machine it does not describe.",
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={'console_scripts': ['boom_node = hydrodamp_second_plant.boom_node:main']},
)
