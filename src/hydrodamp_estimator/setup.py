from setuptools import find_packages, setup

package_name = 'hydrodamp_estimator'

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
    description="Block H9: load mass and actuator motion from workport pressures and valve current.",
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'estimator_node = hydrodamp_estimator.estimator_node:main',
            'loader_estimator_node = hydrodamp_estimator.loader_estimator_node:main',
        ],
    },
)
