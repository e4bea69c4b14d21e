from setuptools import find_packages, setup

package_name = 'hydrodamp_controller'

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
    description="Gain-scheduled pressure-feedback damping controller (H10) with a safety supervisor.",
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'controller_node = hydrodamp_controller.controller_node:main',
        ],
    },
)
